// A small URDF robot made of primitives only, for tests of the robot helpers: a box base with two
// visuals; a left arm of one revolute joint to a cylinder tool; a right arm of a prismatic joint
// (box link), a fixed joint (no visual) and a revolute joint to a sphere tool. Joint origins and
// visual origins have non-trivial rpy, so the frame conventions are exercised.
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "augment/scene.h"

namespace testing_common {

inline constexpr const char* kPrimitiveRobotUrdf = R"(<?xml version="1.0"?>
<robot name="primitives">
  <link name="base">
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.2 0.3 0.2"/></geometry></visual>
    <visual><origin xyz="0 0 0.25" rpy="0 0 0.3"/>
      <geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="left_1" type="revolute">
    <parent link="base"/><child link="left_tool"/>
    <origin xyz="0 0.2 0.3" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <link name="left_tool">
    <visual><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.2"/></geometry></visual>
  </link>
  <joint name="right_1" type="prismatic">
    <parent link="base"/><child link="right_link"/>
    <origin xyz="0 -0.2 0.3" rpy="-0.2 0 0.5"/><axis xyz="1 1 0"/>
    <limit lower="-0.1" upper="0.15" effort="1" velocity="1"/>
  </joint>
  <link name="right_link">
    <visual><origin xyz="0 0 0.05" rpy="0.3 -0.4 0.5"/>
      <geometry><box size="0.05 0.06 0.1"/></geometry></visual>
  </link>
  <joint name="right_fixed" type="fixed">
    <parent link="right_link"/><child link="right_wrist"/><origin xyz="0 0 0.1" rpy="0 0.7 0"/>
  </joint>
  <link name="right_wrist"/>
  <joint name="right_2" type="revolute">
    <parent link="right_wrist"/><child link="right_tool"/>
    <origin xyz="0.02 0 0.05" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="right_tool">
    <visual><origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry></visual>
  </link>
</robot>
)";

// Writes the URDF to dir/primitives.urdf; the spec places its base at (0.1, −0.2, 0.3), yawed.
inline augment::RobotSpec writePrimitiveRobot(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  augment::RobotSpec spec;
  spec.urdf = dir / "primitives.urdf";
  std::ofstream(spec.urdf) << kPrimitiveRobotUrdf;
  if (!std::filesystem::is_regular_file(spec.urdf)) {
    throw std::runtime_error("cannot write " + spec.urdf.string());
  }
  spec.X_WB = Eigen::Isometry3d::Identity();
  spec.X_WB.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  spec.X_WB.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  spec.grippers[0].link = "left_tool";
  spec.grippers[1].link = "right_tool";
  return spec;
}

}  // namespace testing_common
