// A synthetic task for augment tests, built in code: a 0.3 m "engine" box standing on a floor, a
// 25-point, 0.8 m rope of radius 1 cm, two states, no robot. State 0 lies across the box top
// (the middle 9 points resting on it, the ends in free space); state 1 is the same rope lifted
// 0.15 m and moved 5 cm in y, entirely in free space. The SDF is analytic (analytic_sdf.h).
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "augment/example.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "common/analytic_sdf.h"

namespace testing_common {

inline const Eigen::Vector3d kBoxCentre{0.0, 0.8, 0.15};
inline const Eigen::Vector3d kBoxHalf{0.15, 0.15, 0.15};
constexpr double kFloorHeight = -0.02;

inline double syntheticDistance(const Eigen::Vector3d& p) {
  return std::min(boxDistance(p, kBoxCentre, kBoxHalf), floorDistance(p, kFloorHeight));
}

inline augment::SignedDistanceField syntheticSdf() {
  return analyticSdf(Eigen::Vector3d(-0.8, 0.0, -0.1), Eigen::Vector3d(0.8, 1.6, 0.9), 0.01,
                     syntheticDistance);
}

// The scene defaults of scene.h (the paper's weights and the original's solver settings), with the
// workspace around the box.
inline augment::Scene syntheticScene() {
  augment::Scene scene;
  scene.name = "synthetic";
  scene.file = "synthetic.json";
  scene.workspace.min = Eigen::Vector3d(-0.7, 0.2, 0.0);
  scene.workspace.max = Eigen::Vector3d(0.7, 1.4, 0.8);
  scene.robot.grippers[0].rope_index = 0;
  scene.robot.grippers[1].rope_index = 24;
  return scene;
}

inline augment::Example syntheticExample(double lift = 0.0) {
  augment::Example ex;
  ex.name = "synthetic_drape";
  ex.scene = "synthetic.json";
  const double z_rest = kBoxCentre.z() + kBoxHalf.z() + 0.01 + lift;  // rope axis 1 cm above
  for (int s = 0; s < 2; ++s) {
    augment::State state;
    const Eigen::Vector3d offset =
        s == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0, 0.05, 0.15);
    for (int i = 0; i < 25; ++i) {
      state.rope.push_back(Eigen::Vector3d(-0.4 + 0.8 * i / 24.0, kBoxCentre.y(), z_rest) + offset);
    }
    state.grippers = {state.rope.front(), state.rope.back()};
    ex.states.push_back(state);
  }
  augment::Action action;
  action.grippers = ex.states[1].grippers;
  ex.actions.push_back(action);
  return ex;
}

}  // namespace testing_common
