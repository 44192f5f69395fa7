// augscope: the command table. Everything a subcommand does lives in its cmd_<name>.cpp.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "augscope_version.h"
#include "cli/commands.h"
#include "cli/warm_heap.h"
#include "core/input_error.h"

namespace {

struct CommandEntry {
  const char* name;
  const char* help;
  cli::Runner (*setup)(CLI::App&);
};

constexpr CommandEntry kCommands[] = {
    {"info", "Print what a scene loads: meshes, robot, examples, timings", cli::setupInfo},
    {"simulate", "Make recordings from waypoint scripts with the rope simulator and IK",
     cli::setupSimulate},
    {"fit-rope", "Fit ordered rope states to a recording's depth-camera clouds (PCD files)",
     cli::setupFitRope},
    {"generate-scene", "Generate a random engine-bay scene and its recordings from a seed",
     cli::setupGenerateScene},
    {"augment", "Augment one recording: augmentations.json, aug_NNN.json, trace.bin, trace.csv",
     cli::setupAugment},
    {"batch", "Augment every recording in a folder, on all cores", cli::setupBatch},
    {"merge", "Merge the outputs of batch/render/evaluate --shard I/N into one folder",
     cli::setupMerge},
    {"render", "Draw a figure of an augmentation run: step, objectives, progress or sheet",
     cli::setupRender},
    {"video", "Make an MP4 of an augmentation's optimization, step by step", cli::setupVideo},
    {"view", "Open a window to step through an augmentation run interactively (needs a display)",
     cli::setupView},
    {"inspect", "Table of augmentations with status, reasons and costs; --report writes figures",
     cli::setupInspect},
    {"evaluate", "Score runs for validity (re-simulation), relevance and diversity, per method",
     cli::setupEvaluate},
    {"learn-valid", "Learn the validity objective f(T) from free-space rope simulation",
     cli::setupLearnValid},
    {"benefit", "Does augmentation help learning? Train is_close classifiers with and without it",
     cli::setupBenefit},
    {"export",
     "Export runs as an HDF5 training dataset (robomimic layout), or one back as recordings",
     cli::setupExport},
    {"export-web", "Write a folder that shows runs in a web browser, offline (three.js)",
     cli::setupExportWeb},
    {"export-gltf", "Write a step, or every step animated, as binary glTF for Blender renders",
     cli::setupExportGltf},
    {"compare", "Compare an image with a golden image: exit 0 match, 1 mismatch, 2 bad input",
     cli::setupCompare},
};

}  // namespace

int main(int argc, char** argv) {
  cli::warmHeap();
  CLI::App cli{"augscope: see and debug optimization-based augmentation of rope manipulation data"};
  cli.set_version_flag("--version", AUGSCOPE_VERSION);
  cli.require_subcommand(1);
  // Bad options are bad input like any other: one line, exit code 2.
  cli.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "augscope: error: " + std::string(e.what()) + " (see --help)\n";
  });
  std::map<std::string, cli::Runner> runners;
  for (const CommandEntry& command : kCommands) {
    runners[command.name] = command.setup(*cli.add_subcommand(command.name, command.help));
  }
  // CLI11 would report an unknown command as a missing one.
  if (argc > 1 && argv[1][0] != '-' && !runners.count(argv[1])) {
    std::string names;
    for (const CommandEntry& command : kCommands)
      names += (names.empty() ? "" : ", ") + std::string(command.name);
    std::fprintf(stderr,
                 "augscope: error: '%s' is not a command; the commands are %s (see --help)\n",
                 argv[1], names.c_str());
    return 2;
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every real parse error is bad input, exit code 2.
    const int code = cli.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (const CommandEntry& command : kCommands) {
      if (cli.got_subcommand(command.name)) return runners[command.name]();
    }
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "augscope: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augscope: internal error: %s\n", e.what());
    return 3;
  }
  return 1;
}
