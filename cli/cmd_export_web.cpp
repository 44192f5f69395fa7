// `augscope export-web RUN|BATCH_DIR... --out DIR [--scene FILE] [--example FILE] [--cache DIR]`
// writes a folder that shows the runs (every run of a batch folder) in a web browser, from
// file:// and offline (cli/web_viewer_folder.h: the viewer, three.js and the runs' data, written
// under a temporary name and renamed into place; an earlier export at DIR is replaced).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/web_viewer_folder.h"
#include "pipeline/progress.h"
#include "pipeline/run_data.h"

namespace cli {
namespace {

namespace fs = std::filesystem;

struct ExportWebCommand {
  std::vector<std::string> inputs;
  pipeline::RunSource source;
  std::string out;
};

int runExportWeb(const ExportWebCommand& c) {
  const auto start = std::chrono::steady_clock::now();
  // Validate: the three.js files exist, the runs load (bad input names its file), DIR may be
  // replaced.
  checkWebViewerFolder(c.out);
  std::vector<std::unique_ptr<pipeline::RunData>> runs;
  pipeline::SceneCache scenes;
  for (const std::string& input : c.inputs) {
    for (const fs::path& file : pipeline::runFilesIn(input)) {
      pipeline::RunSource source = c.source;
      source.run = file.string();
      runs.push_back(std::make_unique<pipeline::RunData>(pipeline::loadRunData(source, scenes)));
    }
  }

  // Compute.
  std::vector<const pipeline::RunData*> run_list;
  int augmentations = 0, steps = 0;
  for (const auto& run : runs) {
    run_list.push_back(run.get());
    for (const auto& r : run->run.augmentations) {
      ++augmentations;
      steps += static_cast<int>(r.trace.steps.size());
    }
  }
  // Two runs named by two arguments open side by side (the page's pair=1).
  const WebViewerWritten written =
      writeWebViewerFolder(run_list, c.inputs.size() == 2 && runs.size() == 2, c.out);
  std::printf(
      "wrote %s: %zu run(s), %d augmentations, %d steps, %.2f MB (data.js %.2f MB, contacts.js "
      "%.2f MB) in %.2f s\n",
      written.dir.c_str(), runs.size(), augmentations, steps, written.bytes / 1e6,
      written.data_bytes / 1e6, written.deferred_bytes / 1e6, pipeline::secondsSince(start));
  return 0;
}

}  // namespace

Runner setupExportWeb(CLI::App& sub) {
  auto c = std::make_shared<ExportWebCommand>();
  sub.add_option("runs", c->inputs,
                 "augmentations.json, its folder, or a batch folder (one run per sub-folder); "
                 "two runs (e.g. two solvers on one example) open side by side")
      ->required();
  sub.add_option("--out", c->out, "Output folder (open DIR/index.html in a browser)")->required();
  sub.add_option("--scene", c->source.scene, "Scene file (default: the one the run names)");
  sub.add_option("--example", c->source.example,
                 "The original example (default: the run's source)");
  sub.add_option("--cache", c->source.cache, "SDF cache folder (default ~/.cache/augscope)");
  return [c] { return runExportWeb(*c); };
}

}  // namespace cli
