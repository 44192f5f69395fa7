// `augscope export RUN|BATCH_DIR... --out FILE.hdf5 [--include-rejected] [--seed S]
//  [--valid-fraction F] [--force]` writes the runs' originals and augmentations as one HDF5 file in
// the robomimic layout (pipeline/hdf5_dataset.h), each demo with its record: source, index,
// attempt, seed, method, solver, status, reasons, transform, costs, re-simulation error, label.
// `augscope export FILE.hdf5 --format recordings --out DIR` writes its demos back as recordings
// DIR/demo_<i>.json that `augment`, `render` and `inspect` read. Nothing is written under the
// final name unless the whole output is complete; an existing output needs --force.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/seed_option.h"
#include "core/input_error.h"
#include "pipeline/dataset.h"
#include "pipeline/hdf5_dataset.h"
#include "pipeline/progress.h"
#include "pipeline/run_data.h"

namespace cli {
namespace {

namespace fs = std::filesystem;

struct ExportCommand {
  std::vector<std::string> inputs;
  std::string format = "hdf5";
  std::string out;
  pipeline::DatasetOptions options;
  bool force = false;
};

std::string counts(const pipeline::Dataset& d) {
  auto n = [&](const char* key) {
    const auto it = d.masks.find(key);
    return it == d.masks.end() ? 0 : static_cast<int>(it->second.size());
  };
  return std::to_string(d.demos.size()) + " demos (" + std::to_string(n("original")) +
         " original, " + std::to_string(n("accepted")) + " accepted, " +
         std::to_string(n("rejected")) + " rejected; train " + std::to_string(n("train")) +
         ", valid " + std::to_string(n("valid")) + ")";
}

int runExport(const ExportCommand& c) {
  // Parse and validate.
  if (c.format != "hdf5" && c.format != "recordings") {
    throw core::InputError("--format is '" + c.format + "', expected hdf5 or recordings");
  }
  const fs::path out = c.out;
  if (fs::exists(out) && !c.force) {
    throw core::InputError(out, "exists; pass --force to replace it");
  }
  const auto start = std::chrono::steady_clock::now();

  // Read, then write.
  pipeline::Dataset dataset;
  if (c.format == "hdf5") {
    std::vector<fs::path> runs;
    for (const std::string& input : c.inputs) {
      for (const fs::path& run : pipeline::runFilesIn(input)) runs.push_back(run);
    }
    dataset = pipeline::datasetFromRuns(runs, c.options);
    pipeline::Hdf5DatasetWriter().write(dataset, out);
  } else {
    if (c.inputs.size() != 1) {
      throw core::InputError("--format recordings reads one HDF5 file, got " +
                             std::to_string(c.inputs.size()) + " inputs");
    }
    dataset = pipeline::readHdf5Dataset(c.inputs.front());
    pipeline::RecordingsWriter().write(dataset, out);
  }
  std::printf("wrote %s: %s in %.2f s\n", out.c_str(), counts(dataset).c_str(),
              pipeline::secondsSince(start));
  return 0;
}

}  // namespace

Runner setupExport(CLI::App& sub) {
  auto c = std::make_shared<ExportCommand>();
  sub.add_option("inputs", c->inputs,
                 "Runs (augmentations.json, run folders, batch folders) of one scene; with "
                 "--format recordings, one HDF5 file")
      ->required();
  sub.add_option("--format", c->format,
                 "hdf5 (robomimic layout; the default) or recordings (an HDF5 file's demos back "
                 "as recordings)");
  sub.add_option("--out", c->out, "Output file (hdf5) or folder (recordings)")->required();
  sub.add_flag("--include-rejected", c->options.include_rejected,
               "Export rejected augmentations too, as their rejected state (mask/rejected)");
  addSeedOption(sub, c->options.seed, "Seed of the train/valid split (default 0)");
  sub.add_option("--valid-fraction", c->options.valid_fraction,
                 "Fraction of the source examples in mask/valid (default 0.1)");
  sub.add_flag("--force", c->force, "Replace an existing output");
  return [c] { return runExport(*c); };
}

}  // namespace cli
