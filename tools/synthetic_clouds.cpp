// synthetic_clouds: writes a raw recording (augment/raw_recording.h) from recordings with known
// ropes, what a depth camera would see of them (augment/synthetic_cloud.h), to try
// `augscope fit-rope` without a camera and to measure it against the truth.
// Usage: synthetic_clouds RECORDING.json... --out DIR [--seed N] [--outliers SHARE] [--points N]
//        [--gaps N] [--max-gap METRES] [--noise METRES]
// Writes DIR/NAME.json and DIR/NAME_state_KKK.pcd per recording. Bad input: one line, exit 2.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "augment/example.h"
#include "augment/scene.h"
#include "augment/synthetic_cloud.h"
#include "core/input_error.h"

int main(int argc, char** argv) {
  std::vector<std::string> recordings;
  std::string out;
  std::uint64_t seed = 0;
  augment::SyntheticCloudOptions options;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw core::InputError(arg + " needs a value");
        return argv[++i];
      };
      if (arg == "--out") {
        out = value();
      } else if (arg == "--seed") {
        seed = std::stoull(value());
      } else if (arg == "--outliers") {
        options.outlier_share = std::stod(value());
      } else if (arg == "--points") {
        options.points = std::stoi(value());
      } else if (arg == "--gaps") {
        options.gaps = std::stoi(value());
      } else if (arg == "--max-gap") {
        options.max_gap = std::stod(value());
      } else if (arg == "--noise") {
        options.noise = std::stod(value());
      } else if (!arg.empty() && arg[0] == '-') {
        throw core::InputError("unknown option " + arg);
      } else {
        recordings.push_back(arg);
      }
    }
    if (out.empty() || recordings.empty())
      throw core::InputError("usage: synthetic_clouds RECORDING.json... --out DIR [--seed N]");
    if (options.points < 1 || options.outlier_share < 0 || options.outlier_share >= 1)
      throw core::InputError("--points must be >= 1 and --outliers in [0, 1)");
    for (const std::string& file : recordings) {
      const augment::Example truth = augment::loadExample(file);
      const augment::Scene scene = augment::loadScene(augment::scenePathOf(truth, file));
      const auto raw =
          augment::writeSyntheticRawRecording(truth, file, out, scene.rope.radius, options, seed);
      std::printf("wrote %s (%zu states)\n", raw.c_str(), truth.states.size());
    }
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "synthetic_clouds: error: %s\n", e.what());
    return 2;
  } catch (const std::logic_error& e) {  // std::stoi and friends on a non-number
    std::fprintf(stderr, "synthetic_clouds: error: bad number (%s)\n", e.what());
    return 2;
  }
  return 0;
}
