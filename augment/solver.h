// Solver: one augmentation of one example by the method of the paper (Section III-B), ending in an
// AugmentationResult that is accepted or rejected with its reasons, never silently replaced by the
// original.
//
// Part 1 (transform): X starts at identity. For each outer step k = 0 … K−1 (scene.solver):
//   1. step toward X_target along the geodesic (se3.h interpolate) by the fraction 1/(K − k) of the
//      remaining way, so that without projection X reaches X_target exactly at k = K−1 (the
//      original stepped a fixed 1/5 in Euler-angle space and reached only ~67% of the target);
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
// Check (scene.acceptance): occupancy flips ≤ max, no new penetrations, bbox violation ≤ max,
// |Δ min distance| ≤ max, the largest IK error ≤ max. Reasons are one line each, e.g.
// "occupancy: 12 points flipped (max 8)".
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "augment/example.h"
#include "augment/moved_points.h"
#include "augment/objectives.h"
#include "augment/robot.h"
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
  bool trace = true;  // record the trace (off for throughput)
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

  // Throws InputError naming the example for joints the robot lacks, joints without a robot, or a
  // rope shorter than the scene's grasp indices.
  AugmentationProblem(const Scene& scene, const SignedDistanceField& sdf, const RobotModel* robot,
                      Example example);
};

enum class AugmentationStatus { kNotRun, kAccepted, kRejected };
std::string_view statusName(AugmentationStatus status);

struct CheckReport {
  OccupancyCounts occupancy;
  double bbox_violation = 0;      // bbox cost (metres, Σ over points and axes)
  double delta_min_distance = 0;  // SDF(q_d) − SDF(p_d), signed, metres
  double max_ik_error = 0;        // metres, over states and grippers (0 when there is no robot)
  bool ik_ran = false;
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

// One full augmentation by optimization (parts 1 and 2 and the check) for a given seed.
AugmentationResult optimizeAugmentation(const AugmentationProblem& problem, std::uint64_t seed,
                                        bool trace);

// All augmentations of an example: index 0 … count−1, each retried with attempts 1 … attempts−1
// (new derived seeds) while rejected; the last attempt is kept. Deterministic for given settings.
std::vector<AugmentationResult> augmentExample(const AugmentationProblem& problem,
                                               const AugmentSettings& settings);
AugmentationResult augmentOne(const AugmentationProblem& problem, const AugmentSettings& settings,
                              int index);

}  // namespace augment
