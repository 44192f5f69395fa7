// RobotModel: a URDF robot reduced to the two kinematic chains from its base (the URDF's root link)
// to the two tool links (orocos KDL), with joint limits. Forward kinematics gives tool positions in
// the world frame; inverse kinematics moves each tool to a target position (position only: the rope
// point it holds), within joint limits, seeded from given joints.
//
// Conventions:
// - Joint vectors hold every movable joint of both chains, left chain first, each in order from
//   the base to the tool (jointNames()). The two chains must not share a movable joint, so each
//   arm is solved on its own.
// - X_WB (RobotSpec) places the URDF root link in the world; targets and outputs are world frame.
// - Movable joints outside the chains (none in the bundled robot) are drawn at 0 (clamped into
//   their limits).
// - Thread safety: a loaded model is immutable; every const method may run concurrently. (KDL's
//   chains are not: KDL::Joint::pose() caches in mutable members, so each call evaluates its own
//   copy of the chain; see robot.cpp.)
//
// IK (solveIk), per arm: damped least squares on the position rows of the KDL Jacobian,
//   dq = W Jᵀ (J W Jᵀ + λ I)⁻¹ e + (I − J⁺J) k (q_seed − q),   λ = |e|² + λ₀,
// with e the tool's position error (clamped to IkOptions::max_step), W a 0/1 diagonal that freezes
// joints sitting on a limit and pushed further out, J⁺ the damped pseudo-inverse, and q clamped to
// its limits after each step. An attempt stops when |e| < tolerance, when the error stops
// improving (IkOptions::stall_iterations) or the step vanishes, or after max_iterations. An arm
// that failed is retried (IkOptions::restarts) from homeJoints() and then from deterministic
// pseudo-random configurations; the best attempt is kept. Per-call workspaces are allocated once
// per arm; the iterations themselves do not allocate.
//
// Clearance (IkClearance, optional): link points closer to an obstacle than margin + influence
// are a second task below the tool task. Each such point p with distance d and outward unit
// gradient n asks for ḋ = gain (margin + influence − d) along n; its row is nᵀ J_p with
// J_p = J_v − [p − o]× J_ω the point Jacobian of its link (origin o), and the step is
//   dq += N J_cᵀ (J_c N J_cᵀ + μ I)⁻¹ (ḋ − J_c dq),   N = I − J⁺ J  (the tool task's null space),
// so the tool still reaches its target while the arm bends away from the obstacle. An attempt
// with clearance also runs until every point is at least `margin` away (or max_iterations).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "augment/example.h"
#include "augment/scene.h"

namespace augment {

struct JointInfo {
  std::string name;
  double lower = 0, upper = 0;  // radians
};

struct IkOptions {
  int max_iterations = 60;       // per arm and attempt
  int restarts = 1;              // extra attempts for an arm that failed (first from home)
  double null_space_gain = 0.1;  // pull toward the seed per iteration (fraction of q_seed − q)
  double max_step = 0.15;        // metres: the task-space error is clamped to this per iteration
  double damping = 1e-4;         // λ₀ (m²)
  int stall_iterations = 8;      // stop an attempt when the error improved < 0.1 % this long
};

// Obstacle avoidance for IK (see the file comment). `distance` returns the obstacle's signed
// distance at a world point and its gradient (outward, unit length where it matters).
struct IkClearance {
  struct LinkPoints {
    std::string link;                  // URDF link on one of the chains
    std::vector<Eigen::Vector3d> p_L;  // points on the link's surface, link frame
  };
  std::vector<LinkPoints> links;
  std::function<double(const Eigen::Vector3d& p_W, Eigen::Vector3d* gradient_W)> distance;
  double margin = 0.005;    // metres every point must keep
  double influence = 0.02;  // metres beyond the margin where the push starts
  double gain = 0.5;        // fraction of the missing clearance asked for per iteration
  int max_points = 12;      // closest points per arm and iteration that enter the task
  // Optional: a radius around p_W within which `distance` stays within `reach` of its value at
  // p_W (a Lipschitz bound, e.g. lipschitzRadius of an SDF grid). With it, IK groups each link's
  // points into runs of consecutive points in one cell of kClearanceGroupCell (list the points
  // cell by cell to make each cell one run) and skips a group whose ball around its centre is
  // certainly farther than margin + influence: none of its points could enter the task.
  std::function<double(const Eigen::Vector3d& p_W, double reach)> lipschitz_radius;
};
inline constexpr double kClearanceGroupCell = 0.04;  // metres: cell edge of the skip groups

struct IkResult {
  std::vector<double> joints;         // all joints, in RobotModel::jointNames() order
  std::array<double, 2> error{0, 0};  // metres from each tool to its target
  // With an IkClearance: each arm's smallest distance of a link point to the obstacle (the
  // clearance model's, not an exact check), exact when below margin + influence; beyond that it
  // may be margin + influence itself (a lower bound: certainly farther points are not evaluated,
  // see IkClearance::lipschitz_radius). Infinite without a clearance task.
  std::array<double, 2> clearance{std::numeric_limits<double>::infinity(),
                                  std::numeric_limits<double>::infinity()};
  int iterations = 0;    // total over both arms and all attempts
  bool success = false;  // both errors below the tolerance
};

struct VisualGeometry {
  std::string link;
  std::filesystem::path mesh;  // resolved absolute path (empty for primitives)
  enum class Kind { kMesh, kBox, kCylinder, kSphere } kind = Kind::kBox;
  // box: xyz; cylinder: (radius, length, 0) along z; sphere: (r, 0, 0); mesh: the URDF scale
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // geometry in link frame
  Eigen::Vector3f color{0.7f, 0.7f, 0.72f};                // URDF material rgb, if given
};

class RobotModel {
 public:
  // Throws core::InputError naming the URDF for a missing file, parse errors, missing tool links,
  // no chain to a tool link, movable joints without finite limits, chains sharing a movable joint.
  static RobotModel load(const RobotSpec& spec);

  const std::vector<JointInfo>& joints() const;  // all movable joints of both chains
  std::vector<std::string> jointNames() const;
  int jointIndex(const std::string& name) const;  // -1 if not a chain joint
  int jointCount() const;
  // Chain arm (0 left, 1 right) owns joints [armOffset(arm), armOffset(arm) + armJointCount(arm)).
  int armOffset(int arm) const;
  int armJointCount(int arm) const;
  const std::filesystem::path& urdfPath() const;
  const Eigen::Isometry3d& X_WB() const;

  // Zero joints clamped into the limits (the bundled URDF's zero is its ready pose).
  std::vector<double> homeJoints() const;
  bool withinLimits(const std::vector<double>& joints, double slack = 1e-9) const;

  // Tool positions in the world frame for the given joints (jointCount() values).
  std::array<Eigen::Vector3d, 2> toolPositions(const std::vector<double>& joints) const;
  // World pose of a tool link (position and orientation).
  Eigen::Isometry3d toolPose(int arm, const std::vector<double>& joints) const;
  // World poses of every visual geometry of every link, for rendering.
  std::vector<std::pair<VisualGeometry, Eigen::Isometry3d>> visuals(
      const std::vector<double>& joints) const;
  // Collision geometry of every link in its link frame: the URDF <collision> elements where a
  // link has any, else its visual geometry. Empty for links with neither.
  std::vector<VisualGeometry> collisionGeometry() const;
  // World pose of every link with collision geometry, in collisionGeometry()'s link order
  // (one pose per geometry entry: X_WL · X_LG).
  std::vector<Eigen::Isometry3d> collisionPoses(const std::vector<double>& joints) const;
  // The arm whose chain moves a link (0 left, 1 right), or -1 for links the joints do not move.
  int armOfLink(const std::string& link) const;

  // Position-only IK of both tools from `seed` (jointCount() values; clamped into the limits).
  // Unreachable targets give success = false with the residual errors of the best attempt.
  IkResult solveIk(const std::array<Eigen::Vector3d, 2>& targets_W, const std::vector<double>& seed,
                   double tolerance, const IkOptions& options = {},
                   const IkClearance* clearance = nullptr) const;
  // For recordings without a seed: from homeJoints() with 8 restarts.
  IkResult solveIkFromHome(const std::array<Eigen::Vector3d, 2>& targets_W, double tolerance) const;

  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  ~RobotModel();

 private:
  RobotModel();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The robot's joint vector (RobotModel::jointNames order) for one state of an example: its joints
// where it names them, the robot's home joints elsewhere.
std::vector<double> robotJoints(const RobotModel& robot, const Example& example, int state);

}  // namespace augment
