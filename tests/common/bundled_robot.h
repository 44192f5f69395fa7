// The bundled bimanual robot (assets/robot/bimanual.urdf) as tests load it without a scene, and
// random joint vectors within its limits.
#pragma once

#include <random>
#include <vector>

#include "augment/robot.h"
#include "common/run_command.h"

namespace testing_common {

// The robot at the base pose it is made for (tools/gen_robot.cpp), holding with its two tools.
inline augment::RobotSpec bundledRobotSpec() {
  augment::RobotSpec spec;
  spec.urdf = sourceDir() / "assets/robot/bimanual.urdf";
  spec.X_WB = Eigen::Isometry3d::Identity();
  spec.X_WB.translation() = Eigen::Vector3d(0, -0.15, -0.6);
  spec.grippers[0].link = "left_tool";
  spec.grippers[1].link = "right_tool";
  return spec;
}

// Each joint uniform in [lower, upper].
inline std::vector<double> randomJoints(const augment::RobotModel& robot, std::mt19937& rng) {
  std::vector<double> q;
  for (const augment::JointInfo& j : robot.joints())
    q.push_back(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));
  return q;
}

}  // namespace testing_common
