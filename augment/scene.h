// Scene: everything about a task setup that stays fixed while examples are augmented: the
// stationary environment (meshes in the world frame; metres, z up), the workspace bounds [s-, s+],
// the transform bounds [T-, T+] for target sampling, objective weights, solver settings and
// acceptance thresholds, SDF grid settings, the robot and its grasps, camera presets and colors.
// The file format is documented in scenes/README.md; loadScene() validates every key.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "augment/mesh.h"
#include "augment/objective_ids.h"

namespace augment {

struct EnvironmentMesh {
  std::string name;
  std::filesystem::path path;  // as resolved against the scene file's folder
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  Eigen::Vector3f color{0.55f, 0.36f, 0.2f};
  TriangleMesh mesh;  // in the world frame (X_WM applied)
  double load_seconds = 0;
};

// Limits of the target transform, per axis: translation in metres, rotation vector in radians about
// the rope's centroid with world-aligned axes.
struct TransformBounds {
  Eigen::Vector3d translation_min = Eigen::Vector3d::Constant(-0.25);
  Eigen::Vector3d translation_max = Eigen::Vector3d::Constant(0.25);
  Eigen::Vector3d rotation_min = Eigen::Vector3d::Constant(-0.5);
  Eigen::Vector3d rotation_max = Eigen::Vector3d::Constant(0.5);
};

// Which part-1 solver runs (solver.h): the paper's projected gradient descent, or the
// contact-keeping solver (contact_solver.h).
enum class SolverKind { kPaper, kContact };
std::string_view solverKindName(SolverKind kind);
bool parseSolverKind(std::string_view name, SolverKind* kind);  // false for an unknown name

struct SolverSettings {
  SolverKind kind = SolverKind::kContact;
  int outer_steps = 5;
  int inner_steps = 25;
  int inner_steps_last = 50;
  double step_size = 0.3;
  double step_decay = 0.95;
  double inner_stop = 3e-4;  // an inner loop ends when its step is shorter than this
  double outer_stop = 1e-3;  // the outer loop ends when T moves less than this
  double gradient_clip_translation = 0.1;
  double gradient_clip_rotation = 0.3;
  // Gaussian-noise baseline: standard deviations of the independent noise.
  double gaussian_sigma_position = 0.03;  // metres, on rope, gripper and action coordinates
  double gaussian_sigma_joint = 0.05;     // radians
};

struct OccupancySettings {
  double contact_margin = 0.005;         // O(p) = [SDF(p) < rope radius + margin]
  double penetration_tolerance = 0.003;  // deeper than this inside is a new penetration
  int points_per_segment = 5;            // densification of the rope for occupancy
};

class ValidModel;  // valid_model.h

struct ValidSettings {
  double max_tilt = 0.35;       // rad; rotation about horizontal axes beyond this costs
  std::filesystem::path model;  // optional learned model (empty: the tilt rule)
  double threshold = 0.1;       // learned model cost is max(threshold, f(T)) (metres)
  // The model file, loaded once by loadScene (or setValidModel); null: the tilt rule.
  std::shared_ptr<const ValidModel> learned;
};

struct AcceptanceThresholds {
  int max_occupancy_flips = 8;
  double max_bbox_violation = 0.02;
  double max_delta_min_distance = 0.055;
  double max_ik_error = 0.005;  // metres between tool link and held rope point
  // Metres of rope-tube depth into the environment beyond the original's (exact geometry).
  double max_tube_penetration = 0.003;
  // Metres: the largest mean point error of a re-simulation from the first state (the original
  // work's is_close threshold); examples the simulator cannot reproduce use their own floor.
  double max_resim_error = 0.05;
};

struct SdfSettings {
  double resolution = 0.01;
  Eigen::Vector3d min{-0.6, 0.0, -0.1};
  Eigen::Vector3d max{0.6, 1.9, 0.8};
};

struct Gripper {
  std::string link;  // tool link name in the URDF
  int rope_index = 0;
};

// The robot section's settings (robotFields), which a run keeps; RobotSpec adds what it does not.
struct RobotSettings {
  double collision_margin = 0.005;  // metres every link keeps from the environment
  int ik_attempts = 8;              // collision-avoiding IK starts per state before rejecting
};

struct RobotSpec : RobotSettings {
  std::filesystem::path urdf;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // robot base in world
  std::array<Gripper, 2> grippers;                         // [0] left, [1] right
};

struct RopeSpec {
  int points = 25;
  double length = 0.8;
  double radius = 0.01;
};

// Thresholds of `augscope fit-rope` (augment/rope_fit.h): a fitted state beyond any is rejected.
struct FitThresholds {
  double max_residual_mean = 0.004;     // metres, mean cloud distance to the fitted tube's surface
  double max_residual_max = 0.04;       // metres, the largest such distance
  double min_coverage = 0.5;            // share of the fitted curve with cloud points near it
  double max_stretch = 0.1;             // |fitted length / rope length - 1|
  double max_walk_disagreement = 0.02;  // metres, RopeFitDiagnostics::walk_disagreement
};

struct CameraPreset {
  std::string name;
  Eigen::Vector3d eye, target, up{0, 0, 1};
  double fov_y_deg = 45;
  int width = 1280, height = 720;
};

struct SceneColors {
  Eigen::Vector3f background{1, 1, 1};
  Eigen::Vector3f rope_first{0.0f, 0.0f, 0.6f};     // #000099
  Eigen::Vector3f rope_last{0.333f, 0.333f, 1.0f};  // #5555ff
  Eigen::Vector3f gripper{0.2f, 0.8f, 0.2f};
  Eigen::Vector3f robot{0.7f, 0.7f, 0.72f};
};

struct Scene {
  std::filesystem::path file;  // the scene file itself
  std::string name;
  std::vector<EnvironmentMesh> environment;
  Aabb workspace;
  TransformBounds transform_bounds;
  ObjectiveWeights weights = kDefaultWeights;
  SolverSettings solver;
  OccupancySettings occupancy;
  ValidSettings valid;
  AcceptanceThresholds acceptance;
  SdfSettings sdf;
  RobotSpec robot;
  RopeSpec rope;
  FitThresholds fit;
  std::vector<CameraPreset> cameras;
  SceneColors colors;
  std::filesystem::path examples_dir;  // optional folder of recordings for this scene

  const CameraPreset* camera(const std::string& name) const;
  std::vector<const TriangleMesh*> meshes() const;
};

// Reads and validates a scene file; throws core::InputError naming the file, the key path and the
// problem.
Scene loadScene(const std::filesystem::path& path);
// Makes the scene use the learned validity model in `model_file` (as given, e.g. from
// --valid-model) instead of what its file says; loads it (core::InputError naming the model file).
void setValidModel(Scene& scene, const std::filesystem::path& model_file);

}  // namespace augment
