// `augscope simulate SCRIPT.json... [--scene S] [--seed N] --out DIR`: runs recording scripts
// (augment/recording_script.h) through the rope simulator and the robot's IK and writes one
// recording per script, DIR/NAME.json. All scripts are simulated before anything is written, so a
// rejected script (IK failure, overstretched or penetrating rope) leaves DIR untouched.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "augment/example.h"
#include "augment/recording_script.h"
#include "augment/sdf.h"
#include "cli/commands.h"
#include "core/input_error.h"
#include "pipeline/recording_simulation.h"

namespace cli {
namespace {

struct SimulateOptions {
  std::vector<std::string> scripts;
  std::string scene;
  std::optional<int> seed;
  std::string out;
  std::string cache;
};

int runSimulate(const SimulateOptions& o) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();
  // Parse and validate every script first.
  std::vector<augment::RecordingScript> scripts;
  std::set<std::string> names;
  for (const std::string& file : o.scripts) {
    augment::RecordingScript script = augment::loadRecordingScript(file);
    if (o.seed) {
      if (*o.seed < 0) throw core::InputError("--seed is negative, expected >= 0");
      script.seed = static_cast<std::uint64_t>(*o.seed);
    }
    if (!o.scene.empty()) script.scene = o.scene;
    if (script.scene.empty()) {
      throw core::InputError(script.file, "has no \"scene\" and no --scene was given");
    }
    if (!names.insert(script.name).second) {
      throw core::InputError(script.file, "name \"" + script.name + "\" is used by another script");
    }
    scripts.push_back(std::move(script));
  }

  // Simulate all of them (scenes, SDFs and robots loaded once each).
  const fs::path out_dir = fs::absolute(o.out).lexically_normal();
  const fs::path cache = o.cache.empty() ? augment::defaultSdfCacheDir() : fs::path(o.cache);
  std::map<fs::path, pipeline::SimulationContext> contexts;
  std::vector<augment::Example> examples;
  for (const augment::RecordingScript& script : scripts) {
    const fs::path scene_file = fs::absolute(script.scene).lexically_normal();
    auto it = contexts.find(scene_file);
    if (it == contexts.end()) {
      it = contexts.emplace(scene_file, pipeline::loadSimulationContext(scene_file, cache)).first;
    }
    const std::string scene_ref = scene_file.lexically_relative(out_dir).generic_string();
    examples.push_back(
        pipeline::simulateScript(it->second, script, scene_ref, /*print_states=*/true));
  }

  // Write.
  fs::create_directories(out_dir);
  for (const augment::Example& example : examples) {
    augment::saveExample(example, out_dir / (example.name + ".json"));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("wrote %zu recordings to %s in %.2f s\n", examples.size(), out_dir.c_str(), seconds);
  return 0;
}

}  // namespace

Runner setupSimulate(CLI::App& sub) {
  auto o = std::make_shared<SimulateOptions>();
  sub.add_option("scripts", o->scripts, "Recording scripts (assets/examples/scripts/*.json)")
      ->required();
  sub.add_option("--scene", o->scene, "Scene file (overrides the scripts' \"scene\")");
  sub.add_option("--seed", o->seed, "Jitter seed for all scripts (overrides their \"seed\")");
  sub.add_option("--out", o->out, "Folder for the recordings (NAME.json each)")->required();
  sub.add_option("--cache", o->cache, "SDF cache folder (default: $AUGSCOPE_CACHE or ~/.cache)");
  return [o]() { return runSimulate(*o); };
}

}  // namespace cli
