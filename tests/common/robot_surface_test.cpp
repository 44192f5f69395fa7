// Robot surface samples (robot_surface.h): the sampling of one triangle (on it, covering it within
// (√5/2)·spacing, about one sample per spacing² of area, no duplicates), and the samples of whole
// robots at random joints lying on their own link's surface: the bundled robot's meshes placed by
// the tests' own URDF kinematics (distance < 1e-9), and a robot of primitives against the analytic
// box, cylinder and sphere.
#include "common/robot_surface.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "augment/scene.h"
#include "common/bundled_robot.h"
#include "common/exact_geometry.h"
#include "common/primitive_robot.h"
#include "common/run_command.h"
#include "common/urdf_kinematics.h"

namespace testing_common {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

using testing_common::randomJoints;

augment::TriangleMesh oneTriangle(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  augment::TriangleMesh m;
  m.vertices = {a, b, c};
  m.triangles = {Eigen::Vector3i(0, 1, 2)};
  return m;
}

TEST(SurfaceSamplesTest, CoverEachTriangleWithinTheBound) {
  const double h = 0.05;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const std::vector<std::array<Vector3d, 3>> triangles = {
      {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0)},          // right, legs 1
      {Vector3d(0, 0, 0), Vector3d(0.5, 0, 0), Vector3d(0.25, 0.01, 0)},  // sliver
      {R * Vector3d(0.1, 0, 0), R * Vector3d(0.3, 0.2, 0.1), R * Vector3d(-0.2, 0.4, 0.3)},
      {Vector3d(0, 0, 0), Vector3d(0.01, 0, 0), Vector3d(0, 0.01, 0)},  // below spacing
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (const auto& [a, b, c] : triangles) {
    const std::vector<Vector3d> samples = surfaceSamples(oneTriangle(a, b, c), h);
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double perimeter = (b - a).norm() + (c - b).norm() + (a - c).norm();
    ASSERT_GE(samples.size(), 3u);
    EXPECT_EQ(samples[0], a);
    EXPECT_EQ(samples[1], b);
    EXPECT_EQ(samples[2], c);
    // About one per h² of area, plus a row along the edges.
    EXPECT_GE(static_cast<double>(samples.size()), area / (h * h)) << samples.size();
    EXPECT_LE(static_cast<double>(samples.size()), 4 + area / (h * h) + 2 * perimeter / h)
        << samples.size();
    std::set<std::array<double, 3>> unique;
    for (const Vector3d& p : samples) {
      EXPECT_LT((closestPointOnTriangle(p, a, b, c) - p).norm(), 1e-14);
      unique.insert({p.x(), p.y(), p.z()});
    }
    EXPECT_EQ(unique.size(), samples.size());
    for (int k = 0; k < 500; ++k) {
      double s = u(rng), t = u(rng);
      if (s + t > 1) std::tie(s, t) = std::make_pair(1 - s, 1 - t);
      const Vector3d x = a + s * (b - a) + t * (c - a);
      double nearest = INFINITY;
      for (const Vector3d& p : samples) nearest = std::min(nearest, (p - x).norm());
      ASSERT_LE(nearest, std::sqrt(5.0) / 2 * h + 1e-12) << x.transpose();
    }
  }
  EXPECT_THROW(
      surfaceSamples(oneTriangle(Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY()), 0),
      std::invalid_argument);
}

TEST(RobotSurfaceTest, BundledSamplesLieOnTheirOwnLinkMesh) {
  const augment::Scene scene = augment::loadScene(sourceDir() / "scenes/engine_bay.json");
  const augment::RobotModel robot = augment::RobotModel::load(scene.robot);
  const RobotSurfaceSampler sampler(robot, 0.01);
  EXPECT_GE(sampler.samplesPerState(), 35000u);  // one per cm² of the robot's 3.59 m²
  std::mt19937 rng(3);
  for (int draw = 0; draw < 3; ++draw) {
    const std::vector<double> q = randomJoints(robot, rng);
    // Each link's meshes, placed by the tests' own kinematics.
    const UrdfPoses poses =
        forwardKinematicsFromUrdf(robot.urdfPath(), robot.X_WB(), robot.jointNames(), q);
    std::map<std::string, ExactEnvironment> link_surface;
    for (const UrdfVisualPose& v : poses.visuals) {
      ASSERT_EQ(v.geometry, "mesh");
      const augment::TriangleMesh mesh_G =
          augment::loadMesh(robot.urdfPath().parent_path() / v.mesh);
      link_surface[v.link].addPart(v.link, augment::transformed(mesh_G, v.X_WG));
    }
    ASSERT_EQ(link_surface.size(), 16u);  // pedestal, torso, 7 links per arm
    const std::vector<LinkSurfaceSample> samples = sampler.samples(q);
    ASSERT_EQ(samples.size(), sampler.samplesPerState());
    std::map<std::string, int> per_link;
    double worst = 0;
    for (const LinkSurfaceSample& s : samples) {
      const auto it = link_surface.find(s.link);
      ASSERT_NE(it, link_surface.end()) << s.link;
      worst = std::max(worst, it->second.unsignedDistance(s.p_W));
      ++per_link[s.link];
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_EQ(per_link.size(), 16u);
    for (const auto& [link, n] : per_link) EXPECT_GE(n, 100) << link;
    // linkMeshes: the same surfaces, closed.
    const auto meshes = sampler.linkMeshes(q);
    ASSERT_EQ(meshes.size(), 16u);
    for (const auto& [link, mesh] : meshes) {
      ExactEnvironment env;
      env.addPart(link, mesh);
      ASSERT_GE(env.shellCount(), 1);
      for (int s = 0; s < env.shellCount(); ++s) EXPECT_TRUE(env.shellClosed(s)) << link;
    }
  }
}

// Analytic signed distances in a geometry frame (URDF conventions).
double boxDistance(const Vector3d& p, const Vector3d& size) {
  const Vector3d q = p.cwiseAbs() - 0.5 * size;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}
double cylinderDistance(const Vector3d& p, double radius, double length) {
  const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - radius, std::abs(p.z()) - length / 2);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

TEST(RobotSurfaceTest, PrimitiveSamplesLieOnTheTrueSurfaces) {
  const fs::path dir =
      fs::temp_directory_path() / ("augscope_robot_surface_" + std::to_string(::getpid()));
  const augment::RobotSpec spec = writePrimitiveRobot(dir);
  const augment::RobotModel robot = augment::RobotModel::load(spec);
  // The primitives of primitive_robot.h, by (link, visual index); `curved` ones are inscribed
  // polyhedra, within kPrimitiveTolerance inside the true surface.
  struct Primitive {
    std::function<double(const Vector3d&)> distance;
    bool curved;
  };
  const std::map<std::pair<std::string, int>, Primitive> primitives = {
      {{"base", 0},
       {[](const Vector3d& p) { return boxDistance(p, Vector3d(0.2, 0.3, 0.2)); }, false}},
      {{"base", 1},
       {[](const Vector3d& p) { return boxDistance(p, Vector3d(0.1, 0.1, 0.1)); }, false}},
      {{"left_tool", 0}, {[](const Vector3d& p) { return cylinderDistance(p, 0.04, 0.2); }, true}},
      {{"right_link", 0},
       {[](const Vector3d& p) { return boxDistance(p, Vector3d(0.05, 0.06, 0.1)); }, false}},
      {{"right_tool", 0}, {[](const Vector3d& p) { return p.norm() - 0.05; }, true}},
  };
  const RobotSurfaceSampler sampler(robot, 0.005);
  std::mt19937 rng(4);
  for (int draw = 0; draw < 3; ++draw) {
    const std::vector<double> q = randomJoints(robot, rng);
    const UrdfPoses poses = forwardKinematicsFromUrdf(spec.urdf, spec.X_WB, robot.jointNames(), q);
    ASSERT_EQ(poses.visuals.size(), primitives.size());
    std::map<std::string, int> per_link;
    for (const LinkSurfaceSample& s : sampler.samples(q)) {
      // On the surface of one of its link's primitives.
      double nearest = INFINITY;
      bool curved = false;
      for (const UrdfVisualPose& v : poses.visuals) {
        if (v.link != s.link) continue;
        const Primitive& primitive = primitives.at({v.link, v.index});
        const double d = primitive.distance(v.X_WG.inverse() * s.p_W);
        if (std::abs(d) < std::abs(nearest))
          std::tie(nearest, curved) = std::make_pair(d, primitive.curved);
      }
      ASSERT_LE(nearest, 1e-12) << s.link;
      ASSERT_GE(nearest, curved ? -kPrimitiveTolerance - 1e-12 : -1e-12) << s.link;
      ++per_link[s.link];
    }
    ASSERT_EQ(per_link.size(), 4u);
    // At least one sample per h² of area (h = 5 mm): base 0.38 m², left cylinder 0.060, right
    // box 0.028, sphere 0.031 (the polyhedra a little less).
    EXPECT_GE(per_link["base"], 15000);
    EXPECT_GE(per_link["left_tool"], 2350);
    EXPECT_GE(per_link["right_link"], 1100);
    EXPECT_GE(per_link["right_tool"], 1200);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace testing_common
