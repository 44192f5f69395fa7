// The subcommands of `augscope`. Each one is a single function pair in its own cmd_<name>.cpp:
// setup registers the subcommand's options on `sub` (storing them in a struct the returned runner
// captures) and returns the runner, which reads top to bottom: parse, validate, compute, write.
// A runner returns the process exit code; bad input is thrown as core::InputError and becomes
// exit code 2 with a one-line message in main.cpp.
#pragma once

#include <functional>

namespace CLI {
class App;
}

namespace cli {

using Runner = std::function<int()>;

Runner setupInfo(CLI::App& sub);
Runner setupCompare(CLI::App& sub);
Runner setupSimulate(CLI::App& sub);
Runner setupGenerateScene(CLI::App& sub);
Runner setupAugment(CLI::App& sub);
Runner setupBatch(CLI::App& sub);
Runner setupMerge(CLI::App& sub);
Runner setupRender(CLI::App& sub);
Runner setupVideo(CLI::App& sub);
Runner setupInspect(CLI::App& sub);
Runner setupEvaluate(CLI::App& sub);
Runner setupView(CLI::App& sub);
Runner setupLearnValid(CLI::App& sub);
Runner setupExport(CLI::App& sub);
Runner setupExportWeb(CLI::App& sub);
Runner setupFitRope(CLI::App& sub);
Runner setupBenefit(CLI::App& sub);
Runner setupExportGltf(CLI::App& sub);

}  // namespace cli
