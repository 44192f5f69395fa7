// Augmentation outputs: what `augscope augment` writes into its output folder DIR, and how the
// renderer reads it back. The schema of augmentations.json is documented in augment/README.md.
//   DIR/augmentations.json  the run: source, seed, settings, moved-point layout, and per
//                           augmentation its status, reasons, transforms, costs, check, the
//                           augmented example inline (recording format) and its step count
//   DIR/trace.bin           the compact trace: every step's exact transform (trace_file.h);
//                           what was evaluated there is recomputed on reading (trace_replay.h)
//   DIR/aug_NNN.json        each ACCEPTED augmentation (NNN = its index) as a recording;
//                           its scene path is relative to DIR (absolute if none exists)
//   DIR/trace.csv           one row per trace step (or per augmentation with --no-trace)
// Every file goes through a temporary file and a rename; augmentations.json is written last.
// Version 1 runs (before 2026-12-23) kept every step evaluated inline under "trace"; they still
// read, complete.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "augment/moved_points.h"
#include "augment/scene.h"
#include "augment/solver.h"

namespace augment {

inline constexpr const char* kAugmentationsFormat = "augscope.augmentations";
inline constexpr int kAugmentationsVersion = 2;

inline constexpr std::array<bool, kObjectiveCount> allObjectives() {
  std::array<bool, kObjectiveCount> all{};
  for (bool& b : all) b = true;
  return all;
}

// The scene settings the run used, recorded so a reader needs no scene file to interpret costs.
struct RunSettings {
  AugmentSettings augment;
  ObjectiveWeights weights = kDefaultWeights;
  SolverSettings solver;
  OccupancySettings occupancy;
  ValidSettings valid;  // the model's file (empty: the tilt rule), never the loaded model
  AcceptanceThresholds acceptance;
  TransformBounds transform_bounds;
  Aabb workspace;
  double rope_radius = 0.01;
  RobotSettings robot;
};
RunSettings runSettings(const Scene& scene, const AugmentSettings& augment);
// The inverse, for recomputing what the run computed: the scene's file, robot spec and rope with
// the settings the run recorded in place of the file's current ones (weights, occupancy, valid,
// acceptance, bounds, workspace, rope radius, robot margins), without its meshes. A learned
// validity model is reused from `scene` when it is the run's, else loaded (core::InputError naming
// the model).
Scene sceneWithRunSettings(const Scene& scene, const RunSettings& settings);

// Per objective (ObjectiveId order): whether a run file has its numbers.
using ObjectiveMask = std::array<bool, kObjectiveCount>;

struct AugmentationRun {
  std::filesystem::path source;  // the example file, as given
  std::filesystem::path scene;   // the scene file used
  std::string example_name;
  RunSettings settings;
  MovedPointLayout layout;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<AugmentationResult> augmentations;
  double seconds = 0;  // wall time of the computation (kept in "timing", outside the results)
  // Read from a version 2 run: each step holds only X, phase, indices and step size until
  // replayTrace (trace_replay.h) recomputes the rest.
  bool compact_trace = false;
  // The objectives the file has numbers for: one added after the run was written is not.
  ObjectiveMask recorded = allObjectives();

  int accepted() const;
};

nlohmann::json augmentationsToJson(const AugmentationRun& run, const std::filesystem::path& dir);
// Reads augmentations.json (file is its path; inline examples resolve their scene from its folder).
// Throws core::InputError naming the file and key path for anything malformed.
AugmentationRun augmentationsFromJson(const nlohmann::json& j, const std::filesystem::path& file);
AugmentationRun loadAugmentations(const std::filesystem::path& file);

std::string traceCsv(const AugmentationRun& run);
std::string recordingFileName(int index);  // "aug_007.json"

// Writes DIR/aug_NNN.json, DIR/trace.csv and DIR/augmentations.json (creating DIR). Earlier
// aug_NNN.json files in DIR that this run did not accept are removed, so DIR describes one run.
void writeAugmentationOutputs(const AugmentationRun& run, const std::filesystem::path& dir);

}  // namespace augment
