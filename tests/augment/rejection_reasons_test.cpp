// Every rejection reason of the acceptance check, each from a case built to fail it, on the
// bundled engine bay with the exact checks on (EnvironmentGeometry, RobotCollision) and, for the
// last, re-simulation: occupancy, penetration, bbox, delta_min_distance, ik, robot, resim.
#include <gtest/gtest.h>

#include <memory>
#include <optional>

#include "augment/environment_geometry.h"
#include "augment/mesh_shapes.h"
#include "augment/robot_collision.h"
#include "augment/solver.h"
#include "common/bundled_bay.h"
#include "common/run_command.h"

namespace augment {
namespace {

using Bay = testing_common::BundledBay;
using testing_common::bundledBay;
using testing_common::bundledRecording;

RigidTransform translation(double x, double y, double z) {
  Vector6d xi = Vector6d::Zero();
  xi.head<3>() << x, y, z;
  return RigidTransform::fromTangent(xi);
}

// The check of the original moved by X (rope, grippers and actions; IK re-solved).
AugmentationResult checked(const AugmentationProblem& p, const RigidTransform& X) {
  AugmentationResult r;
  r.final = X;
  r.augmented = transformExample(p.original, X, p.moved.centroid);
  const RobotSolution robot = solveRobot(p, r.augmented);
  const TransformedPoints q(p.moved, X);
  checkAugmentation(p, q, robot, r);
  if (r.accepted()) checkResimulation(p, r);
  return r;
}

bool hasReason(const AugmentationResult& r, const std::string& prefix) {
  for (const std::string& reason : r.reasons) {
    if (reason.rfind(prefix + ":", 0) == 0) return true;
  }
  return false;
}

std::string reasons(const AugmentationResult& r) {
  std::string all;
  for (const std::string& reason : r.reasons) all += reason + "; ";
  return all;
}

class RejectionReasons : public ::testing::Test {
 protected:
  AugmentationProblem problem(const std::string& name, const Scene* scene = nullptr) const {
    const Bay& b = bundledBay();
    AugmentationProblem p(scene ? *scene : b.scene, b.sdf, &*b.robot, bundledRecording(name));
    p.enableExactChecks(*b.geometry, b.collision.get());
    return p;
  }
};

TEST_F(RejectionReasons, IdentityIsAccepted) {
  const AugmentationResult r = checked(problem("draped_engine"), RigidTransform());
  EXPECT_TRUE(r.accepted()) << reasons(r);
  EXPECT_TRUE(r.check.exact);
}

TEST_F(RejectionReasons, LiftedOffTheEngineLosesOccupancyAndMinDistance) {
  const AugmentationResult r = checked(problem("draped_engine"), translation(0, 0, 0.1));
  EXPECT_TRUE(hasReason(r, "occupancy")) << reasons(r);
  EXPECT_TRUE(hasReason(r, "delta_min_distance")) << reasons(r);
  EXPECT_GE(r.check.occupancy.lost, 9);
}

TEST_F(RejectionReasons, SunkIntoTheEngineIsATubePenetration) {
  const AugmentationResult r = checked(problem("draped_engine"), translation(0, 0, -0.02));
  EXPECT_TRUE(hasReason(r, "penetration")) << reasons(r);
  EXPECT_GE(r.check.occupancy.penetrations, 1);
  EXPECT_GT(r.check.max_tube_depth_excess, 0.01);
  EXPECT_NE(reasons(r).find("into engine"), std::string::npos) << reasons(r);
}

TEST_F(RejectionReasons, OutsideTheWorkspaceIsBbox) {
  const AugmentationResult r = checked(problem("hanging_free"), translation(0, 0, 0.3));
  EXPECT_TRUE(hasReason(r, "bbox")) << reasons(r);
}

TEST_F(RejectionReasons, BeyondTheArmsReachIsIk) {
  const AugmentationResult r = checked(problem("hanging_free"), translation(0, 2.0, 0));
  EXPECT_TRUE(hasReason(r, "ik")) << reasons(r);
}

TEST_F(RejectionReasons, AnArmThroughAnObstacleIsRobot) {
  // The bundled scene plus a post through the draped recording's left forearm in state 0; one IK
  // start, so the clearance task cannot route around it.
  const Bay& b = bundledBay();
  Scene scene = b.scene;
  scene.robot.ik_attempts = 1;
  AugmentationProblem plain(scene, b.sdf, &*b.robot, bundledRecording("draped_engine"));
  Example moved = plain.original;
  const RobotSolution solution = solveRobot(plain, moved);
  ASSERT_FALSE(solution.errors.empty());
  std::vector<double> joints(b.robot->jointCount());
  for (int j = 0; j < b.robot->jointCount(); ++j) {
    joints[j] = moved.states[0].joints[plain.joint_from_example[j]];
  }
  const std::vector<VisualGeometry> geometry = b.robot->collisionGeometry();
  const std::vector<Eigen::Isometry3d> poses = b.robot->collisionPoses(joints);
  Eigen::Vector3d forearm = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < geometry.size(); ++i) {
    if (geometry[i].link != "left_link_5") continue;  // the middle of the forearm's mesh
    const Aabb box = bounds(loadMesh(geometry[i].mesh));
    forearm = poses[i] * (0.5 * (box.min + box.max));
  }
  TriangleMesh post;
  addBoxMinMax(post, forearm - Eigen::Vector3d(0.03, 0.03, 0.03),
               forearm + Eigen::Vector3d(0.03, 0.03, 0.03));
  std::vector<const TriangleMesh*> meshes = scene.meshes();
  meshes.push_back(&post);
  std::vector<std::string> names;
  for (const EnvironmentMesh& m : scene.environment) names.push_back(m.name);
  names.push_back("post");
  const EnvironmentGeometry geometry_with_post(meshes, names);
  const RobotCollision collision(*b.robot, geometry_with_post);
  plain.enableExactChecks(geometry_with_post, &collision);
  const AugmentationResult r = checked(plain, RigidTransform());
  EXPECT_TRUE(hasReason(r, "robot")) << reasons(r);
  EXPECT_NE(reasons(r).find("robot: left_link_"), std::string::npos) << reasons(r);
  EXPECT_NE(reasons(r).find(" inside post by "), std::string::npos) << reasons(r);
}

TEST_F(RejectionReasons, AMotionTheSimulatorDoesNotReproduceIsResim) {
  Scene scene = bundledBay().scene;
  scene.acceptance.max_resim_error = 0.002;  // below what a tilted hanging rope reproduces
  AugmentationProblem p = problem("hanging_free", &scene);
  p.enableResimulation();
  EXPECT_LT(p.resim_floor.mean, 1e-6);  // the simulator made the recording
  Vector6d xi = Vector6d::Zero();
  xi << 0.0, 0.0, -0.05, 0.3, 0.0, 0.0;  // tilted: the hanging shape is no longer at rest
  const AugmentationResult r = checked(p, RigidTransform::fromTangent(xi));
  EXPECT_TRUE(r.check.resim_ran) << reasons(r);
  EXPECT_TRUE(hasReason(r, "resim")) << reasons(r);
  EXPECT_GT(r.check.resim_error, 0.002);
}

}  // namespace
}  // namespace augment
