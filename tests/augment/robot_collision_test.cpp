// RobotCollision on the bundled robot: link–environment distances against boxes placed around the
// robot, collision-free IK that bends an arm around an obstacle its plain IK passes through, and a
// link mesh that is not watertight as bad input.
#include "augment/robot_collision.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "augment/input_error.h"
#include "augment/mesh_shapes.h"
#include "common/analytic_sdf.h"

namespace augment {
namespace {

namespace fs = std::filesystem;

RobotSpec bundledSpec() {
  RobotSpec spec;
  spec.urdf = fs::path(AUGSCOPE_SOURCE_DIR_PATH) / "assets/robot/bimanual.urdf";
  spec.X_WB.translation() = Eigen::Vector3d(0.0, -0.15, -0.6);
  spec.grippers[0].link = "left_tool";
  spec.grippers[1].link = "right_tool";
  return spec;
}

TEST(RobotCollision, FarObstacleGivesNoneAndABoxAroundAToolNamesItsLinks) {
  const RobotModel robot = RobotModel::load(bundledSpec());
  const std::vector<double> home = robot.homeJoints();
  {
    TriangleMesh far;
    addBoxMinMax(far, Eigen::Vector3d(-1, -1, -6), Eigen::Vector3d(1, 1, -5));
    const EnvironmentGeometry env({&far}, {"far"});
    const RobotCollision collision(robot, env);
    EXPECT_TRUE(collision.collisions(home, 0.005).empty());
  }
  const Eigen::Vector3d tool = robot.toolPositions(home)[0];
  TriangleMesh block;
  addBoxMinMax(block, tool - Eigen::Vector3d::Constant(0.05),
               tool + Eigen::Vector3d::Constant(0.05));
  const EnvironmentGeometry env({&block}, {"block"});
  const RobotCollision collision(robot, env);
  const std::vector<LinkCollision> found = collision.collisions(home, 0.005);
  ASSERT_GE(found.size(), 1u);
  for (const LinkCollision& c : found) {
    EXPECT_EQ(c.link.rfind("left_", 0), 0u) << c.link;  // only the left arm is near the block
    EXPECT_LT(c.distance, 0.005);
    EXPECT_EQ(env.partName(c.part), "block");
  }
  EXPECT_LT(found.front().distance, 0.0);  // the hand is inside it
  EXPECT_NE(found.front().describe(env, 0.005).find("inside block by"), std::string::npos);
}

TEST(RobotCollision, ClearanceIkBendsTheArmAroundAnObstacleThePlainSolutionHits) {
  const RobotModel robot = RobotModel::load(bundledSpec());
  const std::vector<double> home = robot.homeJoints();
  std::array<Eigen::Vector3d, 2> targets = robot.toolPositions(home);
  targets[0] += Eigen::Vector3d(-0.05, 0.15, 0.05);
  const IkResult plain = robot.solveIk(targets, home, 1e-3);
  ASSERT_TRUE(plain.success);
  // A slab across the left forearm's middle in the plain solution, 10 cm from the target.
  const std::vector<VisualGeometry> geometry = robot.collisionGeometry();
  const std::vector<Eigen::Isometry3d> poses = robot.collisionPoses(plain.joints);
  Eigen::Vector3d forearm = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < geometry.size(); ++i) {
    if (geometry[i].link != "left_link_5") continue;  // the middle of the forearm's mesh
    const Aabb box = bounds(loadMesh(geometry[i].mesh));
    forearm = poses[i] * (0.5 * (box.min + box.max));
  }
  ASSERT_GT(forearm.norm(), 0.0);
  TriangleMesh slab;
  addBoxMinMax(slab, forearm - Eigen::Vector3d(0.03, 0.03, 0.03),
               forearm + Eigen::Vector3d(0.03, 0.03, 0.03));
  const EnvironmentGeometry env({&slab}, {"slab"});
  const RobotCollision collision(robot, env);
  ASSERT_FALSE(collision.collisions(plain.joints, 0.005).empty());
  const Eigen::Vector3d lo = forearm - Eigen::Vector3d::Constant(0.03);
  const Eigen::Vector3d hi = forearm + Eigen::Vector3d::Constant(0.03);
  const SignedDistanceField sdf = testing_common::analyticSdf(
      forearm - Eigen::Vector3d::Constant(0.6), forearm + Eigen::Vector3d::Constant(0.6), 0.01,
      [&](const Eigen::Vector3d& p) {
        return testing_common::boxDistance(p, 0.5 * (lo + hi), 0.5 * (hi - lo));
      });
  const CollisionFreeIk solved =
      solveIkCollisionFree(robot, &collision, sdf, targets, home, 1e-3, 0.005, 8);
  EXPECT_TRUE(solved.ik.success);
  EXPECT_TRUE(solved.collisions.empty()) << solved.collisions.front().describe(env, 0.005);
  EXPECT_GE(solved.starts, 2);
  EXPECT_LT((robot.toolPositions(solved.ik.joints)[0] - targets[0]).norm(), 1e-3);
}

TEST(RobotCollision, ALinkMeshWithAHoleIsBadInput) {
  const fs::path dir = fs::temp_directory_path() / "augscope_robot_collision_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& entry :
       fs::directory_iterator(fs::path(AUGSCOPE_SOURCE_DIR_PATH) / "assets/robot")) {
    fs::copy_file(entry.path(), dir / entry.path().filename());
  }
  // Drop the last face of the forearm mesh: a hole.
  std::ifstream in(dir / "forearm.obj");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  in.close();
  for (size_t i = lines.size(); i-- > 0;) {
    if (lines[i].rfind("f ", 0) == 0) {
      lines.erase(lines.begin() + static_cast<long>(i));
      break;
    }
  }
  std::ofstream out(dir / "forearm.obj");
  for (const std::string& line : lines) out << line << "\n";
  out.close();
  RobotSpec spec = bundledSpec();
  spec.urdf = dir / "bimanual.urdf";
  const RobotModel robot = RobotModel::load(spec);
  TriangleMesh far;
  addBoxMinMax(far, Eigen::Vector3d(-1, -1, -6), Eigen::Vector3d(1, 1, -5));
  const EnvironmentGeometry env({&far}, {"far"});
  try {
    const RobotCollision collision(robot, env);
    FAIL() << "a link mesh with a hole was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bimanual.urdf"), std::string::npos) << what;
    EXPECT_NE(what.find("forearm.obj"), std::string::npos) << what;
    EXPECT_NE(what.find("not watertight"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace augment
