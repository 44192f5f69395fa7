#include "augment/gaussian.h"

#include <chrono>
#include <utility>

#include "augment/seeds.h"

namespace augment {

AugmentationResult gaussianAugmentation(const AugmentationProblem& problem, std::uint64_t seed,
                                        bool trace, bool contributions) {
  const double position_sigma = problem.scene->solver.gaussian_sigma_position;
  const double joint_sigma = problem.scene->solver.gaussian_sigma_joint;
  const auto start = std::chrono::steady_clock::now();
  AugmentationResult result;
  result.seed = seed;
  result.method = Method::kGaussian;
  Rng rng(seed);
  auto jitter = [&](Eigen::Vector3d& p) {
    for (int a = 0; a < 3; ++a) p[a] += position_sigma * rng.normal();
  };
  Example& noisy = result.augmented;
  noisy = problem.original;
  for (State& state : noisy.states) {
    for (Eigen::Vector3d& p : state.rope) jitter(p);
    for (Eigen::Vector3d& g : state.grippers) jitter(g);
    for (double& j : state.joints) j += joint_sigma * rng.normal();
  }
  for (Action& action : noisy.actions) {
    for (Eigen::Vector3d& g : action.grippers) jitter(g);
  }

  RobotSolution robot;
  if (problem.robot) {
    for (const State& state : noisy.states) {
      std::vector<double> joints(problem.joint_from_example.size(), 0.0);
      for (size_t j = 0; j < joints.size(); ++j) {
        const int e = problem.joint_from_example[j];
        if (e >= 0) joints[j] = state.joints[e];
      }
      const std::array<Eigen::Vector3d, 2> tools = problem.robot->toolPositions(joints);
      robot.tools.push_back(tools);
      robot.collisions.push_back(
          problem.robot_collision
              ? problem.robot_collision->collisions(joints, problem.scene->robot.collision_margin)
              : std::vector<LinkCollision>{});
      robot.errors.push_back({(tools[0] - state.rope[problem.held[0]]).norm(),
                              (tools[1] - state.rope[problem.held[1]]).norm()});
    }
  }
  result.robot_cost = robotCost(robot);

  // The noisy moved points in the same layout as the original ones (not a rigid motion).
  const MovedPoints noisy_points =
      collectMovedPoints(noisy, problem.moved.layout.points_per_segment);
  TransformedPoints q;
  q.moved = &problem.moved;
  q.centroid = problem.moved.centroid;
  q.points = noisy_points.points;
  Evaluation eval;
  evaluateObjectives(problem.objectives, q, trace && contributions, &eval);
  result.final_costs = eval.values;
  checkAugmentation(problem, q, robot, result);
  if (result.accepted()) checkResimulation(problem, result);
  result.trace.contributions = contributions;
  if (trace) {
    TraceStep check;
    check.phase = TracePhase::kCheck;
    check.objectives = eval.values;
    check.robot_cost = result.robot_cost;
    check.contributions = std::move(eval.contributions);
    result.trace.steps.push_back(std::move(check));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace augment
