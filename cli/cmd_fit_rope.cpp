// `augscope fit-rope RAW.json --out FITTED.json [--scene S] [--threads N] [--figure FILE.png]
//  [--figure-state K] [--allow-rejected]`: turns a raw recording, whose states hold a depth
// camera's cloud of the rope (augment/raw_recording.h), into a standard recording of ordered rope
// states (augment/recording_fit.h), with the per-state fit diagnostics under "fit". A cloud that
// gives no rope is bad input (one line naming the file and state, exit 2); a state beyond the
// scene's fit thresholds is printed with its reasons, one line each, and makes the command exit 1
// without output unless --allow-rejected. Nothing is written before everything is fitted; the
// recording and the figure go through a temporary file and a rename. The fit draws no random
// numbers, so its output is the same for every thread count.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "augment/json_reader.h"
#include "augment/raw_recording.h"
#include "augment/recording_fit.h"
#include "cli/commands.h"
#include "core/input_error.h"
#include "pipeline/augment_pipeline.h"
#include "pipeline/rope_fitting.h"
#include "viz/fit_figure.h"

namespace cli {
namespace {

struct FitRopeOptions {
  std::string raw, out, scene, cache, figure;
  int threads = 0;
  int figure_state = -1;
  bool allow_rejected = false;
};

int runFitRope(const FitRopeOptions& o) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();
  // Parse and validate.
  if (o.threads < 0) throw core::InputError("--threads is negative, expected >= 0");
  if (!o.figure.empty() && fs::path(o.figure).extension() != ".png")
    throw core::InputError("--figure " + o.figure + ": expected a .png file");
  const fs::path raw_file = o.raw;
  const fs::path scene_file = pipeline::sceneFileFor(raw_file, o.scene);
  const auto resources = pipeline::loadSceneResources(scene_file, o.cache);
  const augment::Scene& scene = resources->scene;
  augment::RawRecording raw = augment::loadRawRecording(raw_file, scene.rope.points);
  const int states = static_cast<int>(raw.example.states.size());
  if (o.figure_state < -states || o.figure_state >= states)
    throw core::InputError("--figure-state " + std::to_string(o.figure_state) +
                           " is out of range for " + std::to_string(states) + " states");

  // Compute.
  const auto fits = pipeline::fitRawRecording(*resources, raw, o.threads);
  int rejected = 0;
  for (int k = 0; k < states; ++k) {
    const augment::RopeFitDiagnostics& d = fits[k].fit.diagnostics;
    std::printf(
        "state %d (%s): %d of %d points on the rope, residual mean %.4f max %.4f m, "
        "coverage %.3f, stretch %.4f, walks %.4f m apart%s\n",
        k, raw.cloud_names[k].c_str(), d.cloud_points, fits[k].filtered.raw, d.residual_mean,
        d.residual_max, d.coverage, d.stretch, d.walk_disagreement,
        d.from_prior ? ", from the previous state" : "");
    for (const std::string& reason : fits[k].rejections) {
      std::fprintf(stderr, "augscope: fit-rope: %s: states[%d] (%s) rejected: %s\n",
                   raw_file.filename().c_str(), k, raw.cloud_names[k].c_str(), reason.c_str());
    }
    rejected += !fits[k].rejections.empty();
  }
  if (rejected > 0 && !o.allow_rejected) {
    std::fprintf(stderr,
                 "augscope: fit-rope: %d of %d states rejected, nothing written "
                 "(--allow-rejected writes them anyway)\n",
                 rejected, states);
    return 1;
  }

  // Write.
  const fs::path out = fs::absolute(o.out).lexically_normal();
  raw.example.scene =
      fs::absolute(scene_file).lexically_normal().lexically_relative(out.parent_path());
  if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
  if (!o.figure.empty()) {
    const int k = o.figure_state < 0 ? states + o.figure_state : o.figure_state;
    viz::writeFitFigure(scene, raw.clouds[k], fits[k], o.figure);
  }
  const fs::path raw_reference =
      fs::absolute(raw_file).lexically_normal().lexically_relative(out.parent_path());
  augment::writeFileAtomically(
      out, augment::fittedRecordingJson(raw, fits, raw_reference).dump(1) + "\n");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("wrote %s (%d states) in %.2f s\n", out.c_str(), states, seconds);
  return 0;
}

}  // namespace

Runner setupFitRope(CLI::App& sub) {
  auto o = std::make_shared<FitRopeOptions>();
  sub.add_option("raw", o->raw, "Raw recording: states with \"rope\": {\"cloud\": \"FILE.pcd\"}")
      ->required();
  sub.add_option("--out", o->out, "The fitted recording (JSON) to write")->required();
  sub.add_option("--scene", o->scene, "Scene file (overrides the recording's \"scene\")");
  sub.add_option("--threads", o->threads, "Threads for the cloud filtering (0: all cores)");
  sub.add_option("--cache", o->cache, "SDF cache folder (default: $AUGSCOPE_CACHE or ~/.cache)");
  sub.add_option("--figure", o->figure, "Also draw one state's cloud and fit into this PNG");
  sub.add_option("--figure-state", o->figure_state,
                 "The state --figure shows (negative counts from the end; default -1)");
  sub.add_flag("--allow-rejected", o->allow_rejected,
               "Write the recording even when states are beyond the scene's fit thresholds");
  return [o]() { return runFitRope(*o); };
}

}  // namespace cli
