#include "augment/solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "augment/contact_solver.h"
#include "augment/gaussian.h"
#include "augment/seeds.h"
#include "augment/text_format.h"
#include "core/input_error.h"

namespace augment {

namespace {

// Clips each component: translation to ±clip_t, rotation to ±clip_r.
Vector6d clipGradient(const Vector6d& g, double clip_t, double clip_r) {
  Vector6d c;
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(g[a], -clip_t, clip_t);
  for (int a = 3; a < 6; ++a) c[a] = std::clamp(g[a], -clip_r, clip_r);
  return c;
}

}  // namespace

ExactSettings exactSettings(const Scene& scene) {
  ExactSettings e;
  e.radius = scene.rope.radius;
  e.threshold = scene.rope.radius + scene.occupancy.contact_margin;
  e.tube_tolerance = scene.acceptance.max_tube_penetration;
  return e;
}

std::string_view methodName(Method method) {
  return method == Method::kGaussian ? "gaussian" : "optimize";
}

std::string_view statusName(AugmentationStatus status) {
  switch (status) {
    case AugmentationStatus::kAccepted:
      return "accepted";
    case AugmentationStatus::kRejected:
      return "rejected";
    case AugmentationStatus::kNotRun:
      break;
  }
  return "not_run";
}

AugmentationProblem::AugmentationProblem(const Scene& scene_in, const SignedDistanceField& sdf_in,
                                         const RobotModel* robot_in, Example example)
    : scene(&scene_in), sdf(&sdf_in), robot(robot_in), original(std::move(example)) {
  const std::string who = "example " + original.name;
  for (int k = 0; k < 2; ++k) {
    held[k] = scene->robot.grippers[k].rope_index;
    if (held[k] < 0 || held[k] >= static_cast<int>(original.states.front().rope.size())) {
      throw core::InputError(who + ": gripper " + std::to_string(k) + " holds rope point " +
                             std::to_string(held[k]) + ", but the rope has " +
                             std::to_string(original.states.front().rope.size()) + " points");
    }
  }
  moved = collectMovedPoints(original, scene->occupancy.points_per_segment);
  objectives = makeObjectives(*scene, *sdf, moved);
  if (!robot) {
    if (!original.joint_names.empty()) {
      throw core::InputError(who + ": has joints but scene " + scene->file.filename().string() +
                             " has no robot to re-solve them");
    }
    return;
  }
  const std::vector<std::string> names = robot->jointNames();
  for (const std::string& name : names) {
    const auto it = std::find(original.joint_names.begin(), original.joint_names.end(), name);
    if (it == original.joint_names.end()) {
      if (!original.joint_names.empty()) {
        throw core::InputError(who + ": joint_names lacks the robot's joint '" + name + "'");
      }
      joint_from_example.push_back(-1);
    } else {
      joint_from_example.push_back(static_cast<int>(it - original.joint_names.begin()));
    }
  }
}

void AugmentationProblem::enableExactChecks(const EnvironmentGeometry& g,
                                            const RobotCollision* collision) {
  geometry = &g;
  robot_collision = collision;
  exact = exactReference(g, *sdf, original, moved, exactSettings(*scene));
}

void AugmentationProblem::enableResimulation() {
  if (original.states.size() < 2 || original.actions.size() + 1 != original.states.size()) {
    throw core::InputError("example " + original.name + ": re-simulation needs " +
                           std::to_string(original.states.size() - 1) + " actions, it has " +
                           std::to_string(original.actions.size()));
  }
  resimulate = true;
  resim_floor = resimulationError(*sdf, ropeSimSettings(*scene), held, original);
}

double AugmentationProblem::resimLimit() const {
  return std::max(scene->acceptance.max_resim_error, resim_floor.mean);
}

RigidTransform drawTarget(const TransformBounds& bounds, std::uint64_t seed) {
  Rng rng(seed);
  Vector6d xi;
  for (int a = 0; a < 3; ++a)
    xi[a] = rng.uniform(bounds.translation_min[a], bounds.translation_max[a]);
  for (int a = 0; a < 3; ++a)
    xi[3 + a] = rng.uniform(bounds.rotation_min[a], bounds.rotation_max[a]);
  return RigidTransform::fromTangent(xi);
}

RigidTransform solveTransform(const AugmentationProblem& problem, const RigidTransform& X_target,
                              Trace* trace) {
  const SolverSettings& s = problem.scene->solver;
  ObjectiveSet objectives = problem.objectives;
  objectives.target = TargetObjective(X_target);
  const bool with_contributions = trace != nullptr && trace->contributions;

  RigidTransform X;
  TransformedPoints q;
  Evaluation eval;
  int iteration = 0;
  auto record = [&](TracePhase phase, int outer, int inner, double step_size) {
    if (!trace) return;
    trace->steps.push_back(traceStep(iteration, outer, inner, phase, X, eval, step_size));
  };

  for (int k = 0; k < s.outer_steps; ++k) {
    const RigidTransform X_start = X;
    const double fraction = 1.0 / (s.outer_steps - k);
    X = interpolate(X, X_target, fraction);
    q.set(problem.moved, X);
    evaluateObjectives(objectives, q, with_contributions, &eval);
    record(TracePhase::kTarget, k, 0, fraction);
    ++iteration;

    const int inner_steps = k + 1 == s.outer_steps ? s.inner_steps_last : s.inner_steps;
    double alpha = s.step_size;
    for (int i = 0; i < inner_steps; ++i) {
      const Vector6d g = clipGradient(eval.descent_gradient, s.gradient_clip_translation,
                                      s.gradient_clip_rotation);
      const Vector6d step = alpha * g;
      if (step.norm() < s.inner_stop) break;
      X = perturbLeft(X, -step);
      const double used = alpha;
      alpha *= s.step_decay;
      // After the last inner step nothing needs the evaluation but the trace (the next outer
      // iteration moves X first).
      if (trace || i + 1 < inner_steps) {
        q.set(problem.moved, X);
        evaluateObjectives(objectives, q, with_contributions, &eval);
        record(TracePhase::kDescent, k, i, used);
      }
      ++iteration;
    }
    if (distance(X_start, X) < s.outer_stop) break;
  }
  return X;
}

RobotSolution solveRobot(const AugmentationProblem& problem, Example& augmented) {
  RobotSolution solution;
  if (!problem.robot) return solution;
  const RobotModel& robot = *problem.robot;
  const std::vector<JointInfo>& joints = robot.joints();
  const double tolerance = kIkToleranceFraction * problem.scene->acceptance.max_ik_error;
  const bool example_has_joints = !problem.original.joint_names.empty();
  if (!example_has_joints) augmented.joint_names = robot.jointNames();
  std::vector<double> seed(joints.size());
  const std::vector<double> home = robot.homeJoints();
  for (size_t s = 0; s < augmented.states.size(); ++s) {
    const State& recorded = problem.original.states[s];
    for (size_t j = 0; j < joints.size(); ++j) {
      const int e = problem.joint_from_example[j];
      seed[j] = e >= 0 ? recorded.joints[e] : home[j];
    }
    State& state = augmented.states[s];
    const std::array<Eigen::Vector3d, 2> targets = {state.rope[problem.held[0]],
                                                    state.rope[problem.held[1]]};
    CollisionFreeIk solved = solveIkCollisionFree(
        robot, problem.robot_collision, *problem.sdf, targets, seed, tolerance,
        problem.scene->robot.collision_margin, problem.scene->robot.ik_attempts);
    const IkResult& ik = solved.ik;
    solution.ik_starts += solved.starts;
    if (example_has_joints) {
      for (size_t j = 0; j < joints.size(); ++j)
        state.joints[problem.joint_from_example[j]] = ik.joints[j];
    } else {
      state.joints = ik.joints;
    }
    const std::array<Eigen::Vector3d, 2> tools = robot.toolPositions(ik.joints);
    solution.tools.push_back(tools);
    solution.errors.push_back({(tools[0] - targets[0]).norm(), (tools[1] - targets[1]).norm()});
    solution.collisions.push_back(std::move(solved.collisions));
  }
  return solution;
}

double robotCost(const RobotSolution& solution) {
  double total = 0;
  for (const auto& e : solution.errors) total += e[0] + e[1];
  return total;
}

void checkAugmentation(const AugmentationProblem& problem, const TransformedPoints& q,
                       const RobotSolution& robot, AugmentationResult& result) {
  const AcceptanceThresholds& max = problem.scene->acceptance;
  const ObjectiveSet& objectives = problem.objectives;
  CheckReport& c = result.check;
  ExactCheckReport exact;
  c.exact = problem.geometry != nullptr;
  if (c.exact) {
    exact = exactCheck(*problem.geometry, *problem.sdf, problem.exact, result.augmented, q,
                       exactSettings(*problem.scene));
    c.occupancy = exact.occupancy;
    c.max_tube_depth_excess = exact.penetrations.empty() ? 0.0
                                                         : exact.penetrations.front().depth -
                                                               exact.penetrations.front().allowed;
  } else {
    c.occupancy = objectives.occupancy.count(q);
  }
  objectives.bbox.evaluate(q, &c.bbox_violation, nullptr, nullptr);
  c.delta_min_distance = objectives.delta_min_distance.change(q);
  c.ik_ran = !robot.errors.empty();
  c.max_ik_error = 0;
  for (const auto& e : robot.errors) c.max_ik_error = std::max({c.max_ik_error, e[0], e[1]});

  result.reasons.clear();
  if (c.occupancy.flips() > max.max_occupancy_flips) {
    result.reasons.push_back("occupancy: " + std::to_string(c.occupancy.flips()) +
                             " points flipped (" + std::to_string(c.occupancy.lost) + " lost, " +
                             std::to_string(c.occupancy.gained) + " gained; max " +
                             std::to_string(max.max_occupancy_flips) + ")");
  }
  if (c.exact && !exact.penetrations.empty()) {
    const TubePenetration& worst = exact.penetrations.front();
    result.reasons.push_back(format(
        "penetration: %d tube segments too deep, worst %.1f mm into %s at state %d segment %d "
        "(allowed %.1f mm)",
        c.occupancy.penetrations, 1000 * worst.depth,
        problem.geometry->partName(worst.part).c_str(), worst.state, worst.segment,
        1000 * worst.allowed));
  } else if (!c.exact && c.occupancy.penetrations > 0) {
    result.reasons.push_back(
        format("penetration: %d points newly deeper than %.1f mm inside (max 0)",
               c.occupancy.penetrations, 1000 * problem.scene->occupancy.penetration_tolerance));
  }
  if (c.bbox_violation > max.max_bbox_violation) {
    result.reasons.push_back(
        format("bbox: violation %.4f m (max %.4f)", c.bbox_violation, max.max_bbox_violation));
  }
  if (std::abs(c.delta_min_distance) > max.max_delta_min_distance) {
    result.reasons.push_back(format("delta_min_distance: |change| %.4f m (max %.4f)",
                                    std::abs(c.delta_min_distance), max.max_delta_min_distance));
  }
  if (c.ik_ran && !(c.max_ik_error <= max.max_ik_error)) {
    result.reasons.push_back(
        format("ik: error %.2f mm (max %.2f mm)", 1000 * c.max_ik_error, 1000 * max.max_ik_error));
  }
  c.robot_collision_states = 0;
  const LinkCollision* worst_link = nullptr;
  int worst_state = 0;
  for (size_t s = 0; s < robot.collisions.size(); ++s) {
    if (robot.collisions[s].empty()) continue;
    ++c.robot_collision_states;
    const LinkCollision& first = robot.collisions[s].front();
    c.min_robot_clearance = std::min(c.min_robot_clearance, first.distance);
    if (!worst_link || first.distance < worst_link->distance) {
      worst_link = &first;
      worst_state = static_cast<int>(s);
    }
  }
  if (worst_link) {
    result.reasons.push_back(
        "robot: " + worst_link->describe(*problem.geometry, problem.scene->robot.collision_margin) +
        " at state " + std::to_string(worst_state) +
        (c.robot_collision_states > 1 ? " (" + std::to_string(c.robot_collision_states) + " states)"
                                      : ""));
  }
  result.status =
      result.reasons.empty() ? AugmentationStatus::kAccepted : AugmentationStatus::kRejected;
}

void checkResimulation(const AugmentationProblem& problem, AugmentationResult& result) {
  if (!problem.resimulate) return;
  CheckReport& c = result.check;
  c.resim_ran = true;
  c.resim_limit = problem.resimLimit();
  c.resim_error = resimulationError(*problem.sdf, ropeSimSettings(*problem.scene), problem.held,
                                    result.augmented)
                      .mean;
  if (!(c.resim_error <= c.resim_limit)) {
    result.reasons.push_back(format("resim: mean error %.1f mm after re-simulation (max %.1f mm)",
                                    1000 * c.resim_error, 1000 * c.resim_limit));
    result.status = AugmentationStatus::kRejected;
  }
}

AugmentationResult optimizeAugmentation(const AugmentationProblem& problem, std::uint64_t seed,
                                        bool trace, SolverKind solver, bool contributions) {
  const auto start = std::chrono::steady_clock::now();
  AugmentationResult result;
  result.seed = seed;
  result.method = Method::kOptimize;
  result.target = drawTarget(problem.scene->transform_bounds, seed);
  result.trace.contributions = contributions;
  Trace* tr = trace ? &result.trace : nullptr;
  result.final = solver == SolverKind::kContact
                     ? solveTransformKeepingContacts(problem, result.target, tr)
                     : solveTransform(problem, result.target, tr);

  result.augmented = transformExample(problem.original, result.final, problem.moved.centroid);
  const RobotSolution robot = solveRobot(problem, result.augmented);
  result.robot_cost = robotCost(robot);

  ObjectiveSet objectives = problem.objectives;
  objectives.target = TargetObjective(result.target);
  const TransformedPoints q(problem.moved, result.final);
  Evaluation eval;
  evaluateObjectives(objectives, q, trace && contributions, &eval);
  result.final_costs = eval.values;
  checkAugmentation(problem, q, robot, result);
  if (result.accepted()) checkResimulation(problem, result);

  if (tr) {
    const int iteration = static_cast<int>(tr->steps.size());
    const int outer = tr->steps.empty() ? 0 : tr->steps.back().outer;
    TraceStep ik;
    ik.iteration = iteration;
    ik.outer = outer;
    ik.phase = TracePhase::kIk;
    ik.X = result.final;
    ik.objectives = eval.values;
    ik.robot_cost = result.robot_cost;
    for (size_t s = 0; contributions && s < robot.tools.size(); ++s) {
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d& held = result.augmented.states[s].rope[problem.held[k]];
        ik.contributions.push_back({problem.moved.layout.gripperIndex(static_cast<int>(s), k),
                                    ContributionKind::kRobot, held - robot.tools[s][k]});
      }
    }
    TraceStep check = ik;
    check.iteration = iteration + 1;
    check.phase = TracePhase::kCheck;
    check.contributions = std::move(eval.contributions);
    tr->steps.push_back(std::move(ik));
    tr->steps.push_back(std::move(check));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

AugmentationResult augmentOne(const AugmentationProblem& problem, const AugmentSettings& settings,
                              int index) {
  AugmentationResult result;
  double seconds = 0;
  for (int attempt = 0; attempt < std::max(1, settings.attempts); ++attempt) {
    const std::uint64_t seed =
        augmentationSeed(settings.seed, problem.original.name, index, attempt);
    result = settings.method == Method::kGaussian
                 ? gaussianAugmentation(problem, seed, settings.trace, settings.trace_contributions)
                 : optimizeAugmentation(problem, seed, settings.trace,
                                        settings.solver.value_or(problem.scene->solver.kind),
                                        settings.trace_contributions);
    seconds += result.seconds;
    result.index = index;
    result.attempt = attempt;
    if (result.accepted()) break;
  }
  result.seconds = seconds;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "_aug_%03d", index);
  result.augmented.name = problem.original.name + suffix;
  return result;
}

std::vector<AugmentationResult> augmentExample(const AugmentationProblem& problem,
                                               const AugmentSettings& settings) {
  std::vector<AugmentationResult> results;
  results.reserve(settings.count);
  for (int i = 0; i < settings.count; ++i) results.push_back(augmentOne(problem, settings, i));
  return results;
}

std::string AugmentationResult::describe(const std::string& example_name) const {
  std::string line = example_name + " aug " + std::to_string(index) + " (attempt " +
                     std::to_string(attempt) + "): " + std::string(statusName(status));
  for (size_t i = 0; i < reasons.size(); ++i) line += (i == 0 ? ": " : "; ") + reasons[i];
  if (status == AugmentationStatus::kRejected) {
    char buffer[320];
    const Vector6d xi = final.tangent();
    const Vector6d xt = target.tangent();
    std::snprintf(buffer, sizeof buffer,
                  " | method %s seed 0x%016llx tangent [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g]"
                  " target [%.6g, %.6g, %.6g, %.6g, %.6g, %.6g]",
                  std::string(methodName(method)).c_str(), static_cast<unsigned long long>(seed),
                  xi[0], xi[1], xi[2], xi[3], xi[4], xi[5], xt[0], xt[1], xt[2], xt[3], xt[4],
                  xt[5]);
    line += buffer;
  }
  return line;
}

}  // namespace augment
