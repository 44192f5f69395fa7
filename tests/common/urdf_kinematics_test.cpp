// forwardKinematicsFromUrdf (the tests' own URDF kinematics) against hand computations, and
// augment::RobotModel against it: every visual's world pose (RobotModel::visuals) and both tool
// poses (RobotModel::toolPose, through KDL) agree to 1e-9 at random joints, on the bundled robot
// and on a robot of primitives with prismatic, fixed and rotated joints.
#include "common/urdf_kinematics.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <numbers>
#include <random>

#include "augment/robot.h"
#include "augment/scene.h"
#include "common/bundled_robot.h"
#include "common/primitive_robot.h"
#include "common/run_command.h"

namespace testing_common {
namespace {

namespace fs = std::filesystem;

double poseError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

fs::path tempDir(const std::string& name) {
  return fs::temp_directory_path() /
         ("augscope_urdf_kinematics_" + std::to_string(::getpid()) + "_" + name);
}

using testing_common::randomJoints;

// Compares every visual and both tools at `draws` random joint vectors; returns the poses compared.
int compareWithRobotModel(const augment::RobotModel& robot, const augment::RobotSpec& spec,
                          int draws, unsigned seed) {
  std::mt19937 rng(seed);
  int compared = 0;
  for (int d = 0; d < draws; ++d) {
    const std::vector<double> q = randomJoints(robot, rng);
    const UrdfPoses poses =
        forwardKinematicsFromUrdf(robot.urdfPath(), robot.X_WB(), robot.jointNames(), q);
    const auto visuals = robot.visuals(q);
    EXPECT_EQ(visuals.size(), poses.visuals.size());
    std::map<std::string, int> seen;  // visuals of each link so far
    for (const auto& visual : visuals) {
      const auto& g = visual.first;  // a named reference, not a binding: lambdas capture it
      const auto& X_WG = visual.second;
      const int index = seen[g.link]++;
      const auto it = std::find_if(poses.visuals.begin(), poses.visuals.end(), [&](const auto& v) {
        return v.link == g.link && v.index == index;
      });
      if (it == poses.visuals.end()) {
        ADD_FAILURE() << "no visual " << index << " of link " << g.link;
        continue;
      }
      EXPECT_EQ(it->geometry == "mesh", g.kind == augment::VisualGeometry::Kind::kMesh) << g.link;
      if (!it->mesh.empty()) {
        EXPECT_EQ(fs::absolute(robot.urdfPath().parent_path() / it->mesh).lexically_normal(),
                  g.mesh);
      }
      EXPECT_LT(poseError(it->X_WG, X_WG), 1e-9) << g.link << " visual " << index << " draw " << d;
      ++compared;
    }
    for (int arm = 0; arm < 2; ++arm) {
      EXPECT_LT(poseError(poses.X_WL.at(spec.grippers[arm].link), robot.toolPose(arm, q)), 1e-9)
          << spec.grippers[arm].link << " draw " << d;
      ++compared;
    }
  }
  return compared;
}

TEST(UrdfKinematicsTest, BundledRobotAgreesWithRobotModel) {
  const augment::Scene scene = augment::loadScene(sourceDir() / "scenes/engine_bay.json");
  const augment::RobotModel robot = augment::RobotModel::load(scene.robot);
  ASSERT_EQ(robot.jointCount(), 14);
  // 16 mesh visuals (pedestal, torso, 7 per arm) and 2 tools per draw.
  EXPECT_EQ(compareWithRobotModel(robot, scene.robot, 50, 1), 50 * (16 + 2));
}

TEST(UrdfKinematicsTest, PrimitiveRobotAgreesWithRobotModel) {
  const fs::path dir = tempDir("primitives");
  const augment::RobotSpec spec = writePrimitiveRobot(dir);
  const augment::RobotModel robot = augment::RobotModel::load(spec);
  ASSERT_EQ(robot.jointCount(), 3);
  // 5 visuals (2 on the base) and 2 tools per draw.
  EXPECT_EQ(compareWithRobotModel(robot, spec, 50, 2), 50 * (5 + 2));
  fs::remove_all(dir);
}

TEST(UrdfKinematicsTest, HandComputedChain) {
  const fs::path dir = tempDir("hand");
  fs::create_directories(dir);
  const fs::path urdf = dir / "hand.urdf";
  std::ofstream(urdf) << R"(<robot name="hand">
    <link name="a"/><link name="b"/><link name="c"/>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
      <origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/><axis xyz="0 0 1"/>
      <limit lower="-4" upper="4"/></joint>
    <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>
      <origin rpy="1.5707963267948966 0 1.5707963267948966"/><limit lower="0.2" upper="1"/></joint>
  </robot>)";
  const double half_pi = std::numbers::pi / 2;
  // j1 = π/2: b is at (1, 0, 0) turned by π about z. j2 defaults to 0 clamped into [0.2, 1].
  UrdfPoses poses =
      forwardKinematicsFromUrdf(urdf, Eigen::Isometry3d::Identity(), {"j1"}, {half_pi});
  ASSERT_EQ(poses.X_WL.size(), 3u);
  EXPECT_LT((poses.X_WL.at("b").translation() - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT(
      (poses.X_WL.at("b").linear() * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitX()).norm(),
      1e-15);
  // rpy (π/2, 0, π/2) = Rz(π/2)·Rx(π/2) maps x→y, y→z, z→x; the axis defaults to x, so c moves
  // 0.2 along b's y, which is −y in the world: c at (1, −0.2, 0).
  Eigen::Matrix3d R_bc;
  R_bc << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  const Eigen::Isometry3d X_Wc = poses.X_WL.at("c");
  EXPECT_LT((X_Wc.translation() - Eigen::Vector3d(1, -0.2, 0)).norm(), 1e-15);
  EXPECT_LT((poses.X_WL.at("b").linear().transpose() * X_Wc.linear() - R_bc).cwiseAbs().maxCoeff(),
            1e-15);
  // j1 = 0: b's y is −x in the world.
  poses = forwardKinematicsFromUrdf(urdf, Eigen::Isometry3d::Identity(), {"j2", "j1"}, {0.5, 0});
  EXPECT_LT((poses.X_WL.at("c").translation() - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-15);
  EXPECT_THROW(forwardKinematicsFromUrdf(urdf, Eigen::Isometry3d::Identity(), {"nope"}, {0}),
               std::runtime_error);
  EXPECT_THROW(
      forwardKinematicsFromUrdf(dir / "missing.urdf", Eigen::Isometry3d::Identity(), {}, {}),
      std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace testing_common
