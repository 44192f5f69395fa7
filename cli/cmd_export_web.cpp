// `augscope export-web RUN|BATCH_DIR... --out DIR [--scene FILE] [--example FILE] [--cache DIR]`
// writes a folder that shows the runs (every run of a batch folder) in a web browser, from
// file:// and offline: DIR/index.html, app.js and style.css (the viewer, web/), three.min.js and
// OrbitControls.js (copied from Debian's libjs-three), and data.js (the runs' data,
// viz/web_export.h). The folder is written under a temporary name and renamed into place when it
// is complete; an earlier export at DIR (a folder with data.js) is replaced.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>

#include "cli/commands.h"
#include "cli/web_assets.h"
#include "core/input_error.h"
#include "pipeline/progress.h"
#include "pipeline/run_data.h"
#include "pipeline/staged_directory.h"
#include "viz/web_export.h"

namespace cli {
namespace {

namespace fs = std::filesystem;

struct ExportWebCommand {
  std::vector<std::string> inputs;
  pipeline::RunSource source;
  std::string out;
};

// Where three.js is: $AUGSCOPE_THREE_DIR, else Debian's libjs-three.
fs::path threeDir() {
  if (const char* env = std::getenv("AUGSCOPE_THREE_DIR")) return env;
  return "/usr/share/javascript/three";
}
// The three.js files the page loads (classic scripts: a file:// page cannot load ES modules),
// as (source under threeDir(), name in DIR).
constexpr std::pair<const char*, const char*> kThreeFiles[] = {
    {"three.min.js", "three.min.js"},
    {"examples/js/controls/OrbitControls.js", "OrbitControls.js"},
};

void writeText(const fs::path& file, std::string_view text) {
  std::ofstream out(file, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out.good()) throw core::InputError(file.string() + ": cannot write");
}

int runExportWeb(const ExportWebCommand& c) {
  const auto start = std::chrono::steady_clock::now();
  // Validate: the three.js files exist, the runs load (bad input names its file), DIR may be
  // replaced.
  for (const auto& [source, name] : kThreeFiles) {
    if (!fs::is_regular_file(threeDir() / source)) {
      throw core::InputError((threeDir() / source).string() +
                             ": not found (three.js from Debian's libjs-three, which "
                             "scripts/install_deps.sh installs; or set AUGSCOPE_THREE_DIR)");
    }
  }
  pipeline::StagedDirectory::checkReplaceable(c.out, "data.js");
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
  viz::WebData web = viz::webData(run_list);
  // Two runs named by two arguments open side by side (the page's pair=1).
  web.header["side_by_side"] = c.inputs.size() == 2 && runs.size() == 2;
  const std::string data = viz::webDataScript(web);

  // Write: everything into the stage, then one rename.
  pipeline::StagedDirectory dir(c.out, "data.js");
  for (int i = 0; i < kWebAssetCount; ++i)
    writeText(dir.path() / kWebAssets[i].name, kWebAssets[i].text);
  for (const auto& [source, name] : kThreeFiles) {
    std::error_code ec;
    fs::copy_file(threeDir() / source, dir.path() / name, ec);  // follows Debian's symlinks
    if (ec)
      throw core::InputError((threeDir() / source).string() + ": cannot copy: " + ec.message());
  }
  writeText(dir.path() / "data.js", data);
  dir.commit();
  std::uintmax_t bytes = 0;
  for (const auto& e : fs::directory_iterator(dir.finalPath())) bytes += e.file_size();
  std::printf(
      "wrote %s: %zu run(s), %d augmentations, %d steps, %.2f MB (data.js %.2f MB) in %.2f s\n",
      dir.finalPath().c_str(), runs.size(), augmentations, steps, bytes / 1e6, data.size() / 1e6,
      pipeline::secondsSince(start));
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
