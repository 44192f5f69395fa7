// `augscope learn-valid --scene S [--recordings DIR] [--samples N] [--states K] [--seed S]
//  [--centers M] [-j threads] --out MODEL.json`: learns the validity objective L_valid(T) from
// simulation as the paper did (augment/valid_labels.h): draws N transforms from the seed, labels
// each by re-simulating K test states from the recordings in free space, fits kernel ridge
// regression (augment/valid_model.h), prints the held-out error and rank correlation and writes the
// model (temporary file + rename). Labelling runs on all cores with a progress bar on stderr; work
// items are (transform, state) pairs with fixed outputs, so the file is identical for any -j.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>

#include "augment/valid_labels.h"
#include "cli/commands.h"
#include "cli/seed_option.h"
#include "core/input_error.h"
#include "pipeline/augment_pipeline.h"
#include "pipeline/parallel_for.h"
#include "pipeline/progress.h"

namespace cli {
namespace {

struct LearnValidCommand {
  std::string scene;
  std::string recordings;  // empty: the scene's examples folder
  int samples = 2000;
  int states = 4;
  std::uint64_t seed = 0;
  int centers = 256;
  int threads = 0;  // 0: all cores
  std::string out;
};

std::vector<augment::Example> loadRecordings(const std::filesystem::path& folder, int rope_points) {
  const std::vector<std::filesystem::path> files = pipeline::recordingFiles(folder);
  std::vector<augment::Example> examples;
  for (const auto& file : files) examples.push_back(augment::loadExample(file, rope_points));
  return examples;
}

int runLearnValid(const LearnValidCommand& c) {
  // Parse and validate.
  if (c.samples < 20)
    throw core::InputError("--samples must be at least 20, got " + std::to_string(c.samples));
  if (c.states < 1)
    throw core::InputError("--states must be at least 1, got " + std::to_string(c.states));
  if (c.centers < 1)
    throw core::InputError("--centers must be at least 1, got " + std::to_string(c.centers));
  if (c.threads < 0)
    throw core::InputError("-j must be ≥ 0 (0: all cores), got " + std::to_string(c.threads));
  if (c.out.empty()) throw core::InputError("--out is empty, expected a model file");
  const augment::Scene scene = augment::loadScene(c.scene);
  const std::filesystem::path folder =
      c.recordings.empty() ? scene.examples_dir : std::filesystem::path(c.recordings);
  if (folder.empty()) {
    throw core::InputError(scene.file, "names no examples folder; pass --recordings DIR");
  }
  const std::vector<augment::Example> examples = loadRecordings(folder, scene.rope.points);

  // Compute: test states, transforms, labels (in parallel), fit.
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const augment::SignedDistanceField free = augment::freeSpaceSdf();
  const augment::RopeSimSettings sim = augment::ropeSimSettings(scene);
  const std::array<int, 2> held = augment::heldIndices(scene);
  const std::vector<augment::ValidTestState> states =
      augment::validTestStates(free, sim, held, examples, c.states);
  if (states.empty()) throw core::InputError(folder.string() + ": recordings have no actions");
  const std::vector<augment::RigidTransform> transforms =
      augment::sampleValidTransforms(c.seed, c.samples);
  const int k_states = static_cast<int>(states.size());
  const int total = c.samples * k_states;
  std::vector<double> per_item(total, 0.0);
  const int threads = pipeline::threadCount(c.threads, total);
  pipeline::parallelFor(
      total, threads,
      [&](int item) {
        per_item[item] = augment::validLabel(free, sim, held, states[item % k_states],
                                             transforms[item / k_states]);
      },
      pipeline::progressBar("simulations"));
  const double sampling_seconds = elapsed();

  std::vector<augment::Vector6d> inputs;
  std::vector<double> labels;
  for (int i = 0; i < c.samples; ++i) {
    inputs.push_back(transforms[i].tangent());
    double sum = 0;
    for (int k = 0; k < k_states; ++k) sum += per_item[i * k_states + k];
    labels.push_back(sum / k_states);
  }
  nlohmann::json summary;
  summary["scene"] = scene.name;
  summary["seed"] = c.seed;
  summary["samples"] = c.samples;
  summary["simulation"] = "free space (no environment), scene rope settings";
  summary["label"] =
      "mean point distance (m) between X(original result) and the simulated transformed motion, "
      "averaged over the test states";
  summary["sampling"] =
      "t uniform in ±0.25 m per axis; omega = s*v, v uniform in ±pi per axis, s uniform in [0,1); "
      "canonical Log(Exp(omega))";
  nlohmann::json sources = nlohmann::json::array();
  for (const augment::ValidTestState& s : states) sources.push_back(s.source);
  summary["states"] = sources;
  const augment::ValidFit fit = augment::learnValidModel(inputs, labels, c.centers, summary);
  const double fit_seconds = elapsed() - sampling_seconds;

  // Write.
  augment::saveValidModel(fit.model, c.out);
  const nlohmann::json& t = fit.model.training;
  std::printf(
      "learn-valid: %d transforms x %d test states = %d simulations on %d threads, %.1f s\n",
      c.samples, k_states, total, threads, sampling_seconds);
  std::printf("labels (m): mean %.4f, std %.4f, min %.4f, median %.4f, p90 %.4f, max %.4f\n",
              t["labels"]["mean"].get<double>(), t["labels"]["std"].get<double>(),
              t["labels"]["min"].get<double>(), t["labels"]["p50"].get<double>(),
              t["labels"]["p90"].get<double>(), t["labels"]["max"].get<double>());
  std::printf(
      "fit: %zu centres, length scales %.3g (translation) %.3g (rotation), lambda %.0e, %.1f s\n",
      fit.model.centers().size(), fit.model.hyper().length_translation,
      fit.model.hyper().length_rotation, fit.model.hyper().lambda, fit_seconds);
  std::printf(
      "held-out (%d transforms): RMSE %.4f m, MAE %.4f m (label std %.4f m), Spearman rho "
      "%.3f\n",
      fit.test, fit.test_rmse, fit.test_mae, fit.test_label_std, fit.test_spearman);
  std::printf("wrote %s\n", c.out.c_str());
  return 0;
}

}  // namespace

Runner setupLearnValid(CLI::App& sub) {
  auto c = std::make_shared<LearnValidCommand>();
  sub.add_option("--scene", c->scene, "Scene file (rope settings, grippers, examples folder)")
      ->required();
  sub.add_option("--recordings", c->recordings,
                 "Folder of recordings for the test states (default: the scene's examples)");
  sub.add_option("--samples", c->samples, "Transforms to label (default 2000)");
  sub.add_option("--states", c->states, "Test states per transform (default 4)");
  addSeedOption(sub, c->seed, "Seed of the transform draws (default 0)");
  sub.add_option("--centers", c->centers, "Kernel centres of the model at most (default 256)");
  sub.add_option("-j,--threads", c->threads, "Worker threads (default: all cores)");
  sub.add_option("--out", c->out, "Model file to write (JSON)")->required();
  return [c] { return runLearnValid(*c); };
}

}  // namespace cli
