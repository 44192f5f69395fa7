// Solver: one augmentation of one example by the method of the paper (Section III-B), ending in an
// AugmentationResult that is accepted or rejected with its reasons, never silently replaced by the
// original.
//
// Part 1 (transform): X starts at identity. For each outer step k = 0 … K−1 (scene.solver):
//   1. step toward X_target along the geodesic (se3.h interpolate) by the fraction 1/(K − k) of the
//      remaining way, so that without projection X reaches X_target exactly at k = K−1 (a fixed
//      fraction per step would stop short of the target; ../shared/ORIGINAL.md);
//   2. projected gradient descent on Σ β·(bbox, valid, occupancy, delta-min-distance): up to
//      inner_steps (inner_steps_last on the last k) steps X ← perturbLeft(X, −α g), g the weighted
//      gradient clipped per component to ±gradient_clip_translation / ±gradient_clip_rotation,
//      α = step_size · step_decay^i reset every outer step; the loop ends when |α g| < inner_stop
//      (that step is not taken);
//   and the outer loop ends early when X moved less than outer_stop (se3.h distance) during step k.
// X_target is drawn per axis uniformly in scene.transform_bounds (translation, then rotation-vector
// components) from the augmentation's seed (seeds.h).
// Part 2 (robot): for every state, IK moves the tool links to the transformed held rope points
// (scene.robot.grippers[k].rope_index), seeded from the recorded joints, tolerance
// kIkToleranceFraction × acceptance.max_ik_error. The augmented grippers and actions are the
// transformed ones; joints are the IK solution.
// With a RobotCollision (enableExactChecks), IK also keeps every link collision_margin away from
// the environment: plain IK first; if FCL finds a link too close, IK with the clearance task
// (robot.h) from the same seed, then from home and pseudo-random starts, up to robot.ik_attempts
// starts per state; the state keeps the first collision-free solution, else the least colliding.
// Check (scene.acceptance): occupancy flips ≤ max, no new penetrations, bbox violation ≤ max,
// |Δ min distance| ≤ max, the largest IK error ≤ max. Reasons are one line each, e.g.
// "occupancy: 12 points flipped (max 8)". With exact checks enabled, occupancy flips and
// penetrations are decided on exact geometry (exact_check.h: the rope as a tube of its radius),
// every state's robot must be collision-free ("robot: right_link_6 inside pulley by 12.0 mm at
// state 2"), and with re-simulation enabled (enableResimulation) a candidate that passed
// everything else is re-simulated from its first state (evaluation.h) and rejected when its mean
// error exceeds max(acceptance.max_resim_error, the original's own error).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "augment/environment_geometry.h"
#include "augment/evaluation.h"
#include "augment/exact_check.h"
#include "augment/example.h"
#include "augment/moved_points.h"
#include "augment/objectives.h"
#include "augment/robot.h"
#include "augment/robot_collision.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "augment/se3.h"
#include "augment/trace.h"

namespace augment {

inline constexpr double kIkToleranceFraction = 0.2;

enum class Method { kOptimize, kGaussian };
std::string_view methodName(Method method);

struct AugmentSettings {
  int count = 25;          // augmentations per example
  int attempts = 1;        // draws per augmentation until one is accepted
  std::uint64_t seed = 0;  // run seed
  Method method = Method::kOptimize;
  bool trace = true;                // record the trace (off for throughput)
  bool trace_contributions = true;  // and each step's contributions in memory (Trace)
  bool resimulate = true;  // re-simulate candidates (AugmentationProblem::enableResimulation)
  std::optional<SolverKind> solver;  // part-1 solver; unset: the scene's solver.kind
};

// Everything fixed per example, built once and shared (read-only) by all its augmentations.
struct AugmentationProblem {
  const Scene* scene = nullptr;
  const SignedDistanceField* sdf = nullptr;
  const RobotModel* robot = nullptr;  // null: no IK (the example must then have no joints)
  Example original;
  MovedPoints moved;
  ObjectiveSet objectives;  // target unset
  // For each robot joint (RobotModel::jointNames order), its index in original.joint_names, or −1.
  std::vector<int> joint_from_example;
  std::array<int, 2> held{0, 0};  // rope indices held by the left/right gripper

  // Exact checks (enableExactChecks); null: the SDF grid's check alone.
  const EnvironmentGeometry* geometry = nullptr;
  const RobotCollision* robot_collision = nullptr;
  ExactReference exact;
  // Re-simulation (enableResimulation): the original's own error is the simulator's floor.
  bool resimulate = false;
  ResimulationError resim_floor;

  // Throws core::InputError naming the example for joints the robot lacks, joints without a robot,
  // or a rope shorter than the scene's grasp indices.
  AugmentationProblem(const Scene& scene, const SignedDistanceField& sdf, const RobotModel* robot,
                      Example example);
  // Decides occupancy and penetration on `geometry` and checks the robot's links (when
  // robot_collision is given; it must be built on the same geometry and robot).
  void enableExactChecks(const EnvironmentGeometry& geometry, const RobotCollision* collision);
  // Re-simulates every candidate that passes the other checks; measures the floor once here.
  // Needs states.size() − 1 actions (core::InputError otherwise).
  void enableResimulation();
  // The re-simulation limit: max(acceptance.max_resim_error, the floor).
  double resimLimit() const;
};

enum class AugmentationStatus { kNotRun, kAccepted, kRejected };
std::string_view statusName(AugmentationStatus status);

struct CheckReport {
  OccupancyCounts occupancy;
  double bbox_violation = 0;      // bbox cost (metres, Σ over points and axes)
  double delta_min_distance = 0;  // SDF(q_d) − SDF(p_d), signed, metres
  double max_ik_error = 0;        // metres, over states and grippers (0 when there is no robot)
  bool ik_ran = false;
  bool exact = false;                // occupancy and penetration decided on exact geometry
  double max_tube_depth_excess = 0;  // metres beyond the allowed depth (0: none), exact only
  int robot_collision_states = 0;    // states whose robot is too close to the environment
  double min_robot_clearance = std::numeric_limits<double>::infinity();  // metres (exact)
  bool resim_ran = false;
  double resim_error = 0;  // mean re-simulation error (metres), when resim_ran
  double resim_limit = 0;
};

struct AugmentationResult {
  int index = 0;
  int attempt = 0;
  std::uint64_t seed = 0;
  Method method = Method::kOptimize;
  AugmentationStatus status = AugmentationStatus::kNotRun;
  std::vector<std::string> reasons{"not run"};
  RigidTransform target;  // X_target (identity for the Gaussian baseline)
  RigidTransform final;   // the solved X (identity for the Gaussian baseline)
  ObjectiveValues final_costs;
  double robot_cost = 0;  // L_robot = Σ |tool − held point| over states and grippers
  CheckReport check;
  Example augmented;
  Trace trace;
  double seconds = 0;

  bool accepted() const { return status == AugmentationStatus::kAccepted; }
  // One line: status, reasons; for rejected ones also the seed and the transform as numbers, ready
  // to paste into a regression test.
  std::string describe(const std::string& example_name) const;
};

// X_target for a seed (the first draws of Rng(seed)).
RigidTransform drawTarget(const TransformBounds& bounds, std::uint64_t seed);

// Part 1 only: the solved transform (and the trace of its steps when trace != null).
RigidTransform solveTransform(const AugmentationProblem& problem, const RigidTransform& X_target,
                              Trace* trace);

// Part 2 result: per state, the IK error and the tool positions of both grippers.
struct RobotSolution {
  std::vector<std::array<double, 2>> errors;
  std::vector<std::array<Eigen::Vector3d, 2>> tools;
  // Per state, the links too close to the environment in the kept solution (with exact checks).
  std::vector<std::vector<LinkCollision>> collisions;
  int ik_starts = 0;  // IK starts over all states
};
// Sets the joints of `augmented` (rope already transformed) by IK for every state. Without a robot
// model it does nothing and returns empty lists.
RobotSolution solveRobot(const AugmentationProblem& problem, Example& augmented);
// L_robot and the largest single error of a solution.
double robotCost(const RobotSolution& solution);

// The acceptance check for augmented moved points q (any positions in MovedPoints layout, not
// necessarily rigid) and the robot's errors; fills result.check, status and reasons.
void checkAugmentation(const AugmentationProblem& problem, const TransformedPoints& q,
                       const RobotSolution& robot, AugmentationResult& result);

// Re-simulates an accepted result when the problem has re-simulation enabled; rejects it when
// its error exceeds problem.resimLimit().
void checkResimulation(const AugmentationProblem& problem, AugmentationResult& result);

// The exact-check settings of a scene (rope radius, θ, tube tolerance).
ExactSettings exactSettings(const Scene& scene);

// One full augmentation by optimization (parts 1 and 2 and the check) for a given seed.
// contributions: Trace::contributions when tracing.
AugmentationResult optimizeAugmentation(const AugmentationProblem& problem, std::uint64_t seed,
                                        bool trace, SolverKind solver = SolverKind::kPaper,
                                        bool contributions = true);

// All augmentations of an example: index 0 … count−1, each retried with attempts 1 … attempts−1
// (new derived seeds) while rejected; the last attempt is kept. Deterministic for given settings.
std::vector<AugmentationResult> augmentExample(const AugmentationProblem& problem,
                                               const AugmentSettings& settings);
AugmentationResult augmentOne(const AugmentationProblem& problem, const AugmentSettings& settings,
                              int index);

}  // namespace augment
