// The steps `augscope augment` and `augscope batch` share: options, loading an example with its
// scene (the SDF and robot loaded once per scene), running its augmentations, and the summary
// table (cli/augment_options.h registers the options). The method itself is in augment/solver.h.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "augment/augmentation_io.h"
#include "augment/environment_geometry.h"
#include "augment/example.h"
#include "augment/robot.h"
#include "augment/robot_collision.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "augment/solver.h"

namespace pipeline {

struct AugmentOptions {
  std::string scene;  // empty: the scene the example names
  int count = 25;
  std::uint64_t seed = 0;
  int attempts = 1;
  std::string method = "optimize";
  bool no_trace = false;
  std::string out;
  std::string cache;        // SDF cache folder; empty: augment::defaultSdfCacheDir()
  std::string valid_model;  // learned validity model replacing the scene's valid settings
  std::string solver;       // paper or contact; empty: the scene's solver.kind
  bool no_resim = false;    // skip the re-simulation check
};

// Validates the shared options (throws core::InputError) and converts them.
augment::AugmentSettings augmentSettings(const AugmentOptions& o);

struct SceneResources {
  augment::Scene scene;
  augment::SignedDistanceField sdf;
  std::optional<augment::RobotModel> robot;  // absent when the scene names no URDF
  augment::SdfBuildStats sdf_stats;
  // Exact geometry for the acceptance check (FCL), and the robot's links on it.
  std::unique_ptr<augment::EnvironmentGeometry> geometry;
  std::unique_ptr<augment::RobotCollision> robot_collision;
};
// valid_model: if set, the learned validity model to use instead of the scene's (loaded once here).
std::shared_ptr<const SceneResources> loadSceneResources(const std::filesystem::path& scene_file,
                                                         const std::string& cache,
                                                         const std::string& valid_model = "");

// The scene file for an example: `scene_override` if set, else the one the example names
// (resolved from the example's folder). Throws core::InputError naming the example file.
std::filesystem::path sceneFileFor(const std::filesystem::path& example_file,
                                   const std::string& scene_override);

// The recordings (*.json) of a folder, sorted by name. Throws core::InputError for a missing folder
// or one without recordings.
std::vector<std::filesystem::path> recordingFiles(const std::filesystem::path& folder);

// Reads an example and checks it against the scene (rope point count, joint names).
augment::Example loadExampleFor(const std::filesystem::path& example_file,
                                const SceneResources& resources);

// The problem with the exact checks on, and re-simulation when settings.resimulate.
augment::AugmentationProblem makeProblem(const SceneResources& resources, augment::Example example,
                                         const augment::AugmentSettings& settings = {});

// The run record (everything but the augmentations, which the caller fills).
augment::AugmentationRun runHeader(const std::filesystem::path& example_file,
                                   const SceneResources& resources,
                                   const augment::AugmentationProblem& problem,
                                   const augment::AugmentSettings& settings);

// The summary table: one row per augmentation with status and final weighted costs (β L, as inspect
// shows them), then one line per rejected augmentation with its reasons, seed and transform, then
// the totals.
std::string summaryTable(const augment::AugmentationRun& run);

}  // namespace pipeline
