// `augscope augment EXAMPLE.json [--scene S] [-n 25] [--seed N] [--attempts K]
//  [--method optimize|gaussian] [--no-trace] [--valid-model FILE] --out DIR`: augments one
// recording and writes DIR/augmentations.json, DIR/aug_NNN.json (accepted ones), DIR/trace.bin and
// DIR/trace.csv (augment/augmentation_io.h), then prints the summary table. Nothing is written
// unless every input is valid and every augmentation was computed.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/augment_options.h"
#include "cli/commands.h"

namespace cli {
namespace {

struct AugmentCommand {
  std::string example;
  pipeline::AugmentOptions options;
};

int runAugment(const AugmentCommand& c) {
  // Parse and validate.
  const augment::AugmentSettings settings = pipeline::augmentSettings(c.options);
  const std::filesystem::path example_file = c.example;
  const std::filesystem::path scene_file = pipeline::sceneFileFor(example_file, c.options.scene);
  const std::shared_ptr<const pipeline::SceneResources> resources =
      pipeline::loadSceneResources(scene_file, c.options.cache, c.options.valid_model);
  const augment::AugmentationProblem problem = pipeline::makeProblem(
      *resources, pipeline::loadExampleFor(example_file, *resources), settings);

  // Compute.
  augment::AugmentationRun run = pipeline::runHeader(example_file, *resources, problem, settings);
  const auto start = std::chrono::steady_clock::now();
  run.augmentations = augment::augmentExample(problem, settings);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Write.
  augment::writeAugmentationOutputs(run, c.options.out);
  std::fputs(pipeline::summaryTable(run).c_str(), stdout);
  std::printf("wrote %s/augmentations.json, %d recordings, trace.bin, trace.csv\n",
              c.options.out.c_str(), run.accepted());
  return 0;
}

}  // namespace

Runner setupAugment(CLI::App& sub) {
  auto c = std::make_shared<AugmentCommand>();
  sub.add_option("example", c->example, "Recording to augment (assets/examples/*.json)")
      ->required();
  addAugmentOptions(sub, c->options);
  return [c] { return runAugment(*c); };
}

}  // namespace cli
