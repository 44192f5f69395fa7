// TraceReplay: recomputes what a compact trace (trace_file.h) leaves out. Every objective is a
// deterministic function of the transform, so evaluating the run's objectives at each step's X
// gives the costs, gradients and per-point contributions the solver had there, to the last bit:
// the same code on the same inputs (the original moved points, the run's settings, the scene's
// SDF). The IK step's contributions (held rope point − tool position) come from forward
// kinematics of the joints the run stored.
#pragma once

#include <array>
#include <filesystem>

#include "augment/augmentation_io.h"
#include "augment/moved_points.h"
#include "augment/objectives.h"
#include "augment/robot.h"
#include "augment/scene.h"

namespace augment {

struct TraceReplay {
  ObjectiveSet objectives;  // the run's (target unset)
  const MovedPoints* moved = nullptr;
  const RobotModel* robot = nullptr;  // null: the run had no robot, its IK steps no contributions
  std::array<int, 2> held{0, 0};
  // The objectives whose final costs are checked: those the run recorded (AugmentationRun).
  ObjectiveMask checked = allObjectives();

  // `scene` from sceneWithRunSettings; `moved` must outlive the replay.
  TraceReplay(const Scene& scene, const SignedDistanceField& sdf, const MovedPoints& moved,
              const RobotModel* robot);
};

// Fills every step's objectives, contributions and robot cost. Then checks the replay against
// what the run recorded: the check step's costs must equal the final costs, and the IK step's
// errors the robot cost, bit for bit. Throws core::InputError naming `run_file` when they differ
// (the scene, its SDF or the example changed since the run).
void replayTrace(const TraceReplay& replay, AugmentationResult& result,
                 const std::filesystem::path& run_file);

}  // namespace augment
