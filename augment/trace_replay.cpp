#include "augment/trace_replay.h"

#include <cmath>
#include <cstring>

#include "augment/text_format.h"
#include "core/input_error.h"

namespace augment {

namespace {

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

TraceReplay::TraceReplay(const Scene& scene, const SignedDistanceField& sdf,
                         const MovedPoints& moved_points, const RobotModel* robot_model)
    : objectives(makeObjectives(scene, sdf, moved_points)),
      moved(&moved_points),
      robot(robot_model),
      held{scene.robot.grippers[0].rope_index, scene.robot.grippers[1].rope_index} {}

void replayTrace(const TraceReplay& replay, AugmentationResult& r,
                 const std::filesystem::path& run_file) {
  ObjectiveSet objectives = replay.objectives;
  const bool gaussian = r.method == Method::kGaussian;
  if (!gaussian) objectives.target = TargetObjective(r.target);
  const MovedPoints& moved = *replay.moved;

  TransformedPoints q;
  Evaluation eval;
  for (TraceStep& step : r.trace.steps) {
    if (gaussian) {
      // The noisy points are not a rigid motion of the original ones (gaussian.cpp).
      q.moved = &moved;
      q.X = RigidTransform();
      q.centroid = moved.centroid;
      q.points = collectMovedPoints(r.augmented, moved.layout.points_per_segment).points;
    } else {
      q.set(moved, step.X);
    }
    evaluateObjectives(objectives, q, true, &eval);
    step.objectives = eval.values;
    step.contributions = eval.contributions;
    step.robot_cost = std::numeric_limits<double>::quiet_NaN();
    if (step.phase != TracePhase::kIk && step.phase != TracePhase::kCheck) continue;
    step.robot_cost = r.robot_cost;
    if (step.phase != TracePhase::kIk) continue;
    step.contributions.clear();
    if (!replay.robot || r.augmented.joint_names.empty()) continue;
    double robot_cost = 0;
    for (size_t s = 0; s < r.augmented.states.size(); ++s) {
      const State& state = r.augmented.states[s];
      const std::array<Eigen::Vector3d, 2> tools =
          replay.robot->toolPositions(robotJoints(*replay.robot, r.augmented, static_cast<int>(s)));
      std::array<double, 2> errors{};
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d error = state.rope[replay.held[k]] - tools[k];
        step.contributions.push_back(
            {moved.layout.gripperIndex(static_cast<int>(s), k), ContributionKind::kRobot, error});
        errors[k] = error.norm();
      }
      robot_cost += errors[0] + errors[1];
    }
    if (!sameBits(robot_cost, r.robot_cost)) {
      throw core::InputError(run_file,
                             format("augmentation %d does not replay: the IK step's robot cost is "
                                    "%.17g, the run recorded %.17g (the robot's URDF changed since "
                                    "the run)",
                                    r.index, robot_cost, r.robot_cost));
    }
  }
  if (r.trace.steps.empty()) return;
  const ObjectiveValues& last = r.trace.steps.back().objectives;
  for (int id = 0; id < kObjectiveCount; ++id) {
    if (!replay.checked[id] || sameBits(last[id].cost, r.final_costs[id].cost)) continue;
    throw core::InputError(
        run_file, format("augmentation %d does not replay: its %s cost at the final transform is "
                         "%.17g, the run recorded %.17g (the scene, its SDF or the example changed "
                         "since the run)",
                         r.index, std::string(kObjectiveNames[id]).c_str(), last[id].cost,
                         r.final_costs[id].cost));
  }
}

}  // namespace augment
