// The exact geometric oracle (exact_geometry.h) against closed-form answers: a unit cube (faces,
// edges, corners, inside depth, random points against the analytic box distance), a closed
// 64-sided cylinder mesh (exact polyhedron answers, and the true cylinder within the sagitta), two
// overlapping boxes (the union's depth and its lower bound), an open shell (generalized winding
// number), tube depths with their spacing/2 error bound, and the bundled engine bay.
#include "common/exact_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "augment/scene.h"
#include "common/primitive_meshes.h"
#include "common/run_command.h"

namespace testing_common {
namespace {

using Eigen::Vector3d;

// Exact signed distance to the axis-aligned box [lo, hi] (negative inside).
double analyticBox(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  const Vector3d centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const Vector3d q = (p - centre).cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Exact signed distance to the solid cylinder of `radius` about z, z in [−h, h].
double analyticCylinder(const Vector3d& p, double radius, double h) {
  const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - radius, std::abs(p.z()) - h);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double signedVolume(const augment::TriangleMesh& m) {
  double v = 0;
  for (const Eigen::Vector3i& t : m.triangles) {
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  }
  return v;
}

augment::TriangleMesh concatenated(const augment::TriangleMesh& a, const augment::TriangleMesh& b) {
  augment::TriangleMesh m = a;
  const int offset = static_cast<int>(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const Eigen::Vector3i& t : b.triangles)
    m.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  return m;
}

ExactEnvironment unitCube() {
  ExactEnvironment env;
  env.addPart("cube", boxMesh(Vector3d::Zero(), Vector3d::Ones()));
  return env;
}

TEST(PrimitiveMeshesTest, AreClosedAndOutward) {
  EXPECT_NEAR(signedVolume(boxMesh(Vector3d(0, 0, 0), Vector3d(1, 2, 3))), 6.0, 1e-12);
  const int n = 64;
  const double cylinder = n / 2.0 * 0.25 * std::sin(2 * std::numbers::pi / n) * 1.0;
  EXPECT_NEAR(signedVolume(cylinderMesh(0.5, 1.0, n)), cylinder, 1e-12);
  const double sphere = signedVolume(sphereMesh(1.0, 32, 64));
  EXPECT_GT(sphere, 0.98 * 4.0 / 3.0 * std::numbers::pi);
  EXPECT_LT(sphere, 4.0 / 3.0 * std::numbers::pi);
  ExactEnvironment env;
  env.addPart("box", boxMesh(Vector3d::Zero(), Vector3d::Ones()));
  env.addPart("cylinder", cylinderMesh(0.5, 1.0, n));
  env.addPart("sphere", sphereMesh(1.0, 8, 16));
  ASSERT_EQ(env.shellCount(), 3);
  for (int s = 0; s < env.shellCount(); ++s) EXPECT_TRUE(env.shellClosed(s)) << s;
  EXPECT_EQ(segmentsFor(0.05, 1e-4), 50);  // 0.05 (1 − cos(π/50)) = 9.9e-5
}

TEST(ExactEnvironmentTest, CubeFacesEdgesAndCorners) {
  const ExactEnvironment env = unitCube();
  int part = -2;
  EXPECT_NEAR(env.unsignedDistance(Vector3d(0.5, 0.5, 1.3), &part), 0.3, 1e-15);
  EXPECT_EQ(part, 0);
  EXPECT_NEAR(env.unsignedDistance(Vector3d(0.3, -0.25, 0.6)), 0.25, 1e-15);
  EXPECT_NEAR(env.unsignedDistance(Vector3d(1.2, 0.5, 1.4)), std::sqrt(0.04 + 0.16), 1e-15);
  EXPECT_NEAR(env.unsignedDistance(Vector3d(-0.1, -0.2, -0.3)), std::sqrt(0.14), 1e-15);
  EXPECT_NEAR(env.unsignedDistance(Vector3d(0.5, 0.5, 0.5)), 0.5, 1e-15);  // unsigned inside
  EXPECT_NEAR(env.signedDistance(Vector3d(1.2, 0.5, 1.4)), std::sqrt(0.2), 1e-15);
}

TEST(ExactEnvironmentTest, CubeInsideOutsideAndDepth) {
  const ExactEnvironment env = unitCube();
  EXPECT_NEAR(env.windingNumber(Vector3d(0.5, 0.5, 0.5), 0), 1.0, 1e-12);
  EXPECT_NEAR(env.windingNumber(Vector3d(0.9, 0.1, 0.2), 0), 1.0, 1e-12);
  EXPECT_NEAR(env.windingNumber(Vector3d(1.5, 0.5, 0.5), 0), 0.0, 1e-12);
  EXPECT_TRUE(env.inside(Vector3d(0.5, 0.5, 0.5)));
  EXPECT_FALSE(env.inside(Vector3d(1.01, 0.5, 0.5)));
  EXPECT_FALSE(env.inside(Vector3d(0.5, 0.5, 0.5 + 1e-12 + 0.5)));
  int part = -2;
  EXPECT_NEAR(env.signedDistance(Vector3d(0.2, 0.5, 0.5), &part), -0.2, 1e-15);
  EXPECT_EQ(part, 0);
  EXPECT_NEAR(env.depth(Vector3d(0.7, 0.9, 0.5)), 0.1, 1e-15);
  EXPECT_EQ(env.depth(Vector3d(1.7, 0.9, 0.5), &part), 0.0);
  EXPECT_EQ(part, -1);
}

TEST(ExactEnvironmentTest, CubeMatchesAnalyticDistanceAtRandomPoints) {
  const ExactEnvironment env = unitCube();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  int inside = 0, outside = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vector3d p(u(rng), u(rng), u(rng));
    const double expected = analyticBox(p, Vector3d::Zero(), Vector3d::Ones());
    ASSERT_NEAR(env.signedDistance(p), expected, 1e-12) << p.transpose();
    ASSERT_EQ(env.inside(p), expected < 0) << p.transpose();
    (expected < 0 ? inside : outside)++;
  }
  EXPECT_GT(inside, 150);  // the cube is 1/8 of the sampled volume
  EXPECT_GT(outside, 1500);
}

TEST(ExactEnvironmentTest, ClosedCylinderMesh) {
  const int n = 64;
  const double r = 0.5, h = 0.5, apothem = r * std::cos(std::numbers::pi / n);
  ExactEnvironment env;
  env.addPart("cylinder", cylinderMesh(r, 2 * h, n));
  ASSERT_EQ(env.shellCount(), 1);
  ASSERT_TRUE(env.shellClosed(0));
  // Above the cap, beyond a vertical edge (vertex direction), beyond a face's middle, at a rim
  // corner, inside near the axis (the apothem is nearer than the caps).
  EXPECT_NEAR(env.signedDistance(Vector3d(0.1, 0.1, h + 0.2)), 0.2, 1e-14);
  EXPECT_NEAR(env.signedDistance(Vector3d(0.8, 0, 0.1)), 0.3, 1e-14);
  const double mid = std::numbers::pi / n;
  EXPECT_NEAR(env.signedDistance(Vector3d(0.8 * std::cos(mid), 0.8 * std::sin(mid), -0.2)),
              0.8 - apothem, 1e-14);
  EXPECT_NEAR(env.signedDistance(Vector3d(0.7, 0, h + 0.2)), std::sqrt(0.08), 1e-14);
  EXPECT_NEAR(env.signedDistance(Vector3d(0, 0, 0)), -apothem, 1e-14);
  EXPECT_NEAR(env.signedDistance(Vector3d(0, 0, h - 0.05)), -0.05, 1e-14);
  EXPECT_NEAR(env.tubeDepth(Vector3d(0, 0, 0), Vector3d(0, 0, 0), 0.0), apothem, 1e-14);
  // The true cylinder, within the sagitta r (1 − cos(π/n)).
  const double sagitta = r - apothem;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0;
  for (int k = 0; k < 1000; ++k) {
    const Vector3d p(u(rng), u(rng), u(rng));
    const double d = env.signedDistance(p);
    ASSERT_NEAR(d, analyticCylinder(p, r, h), sagitta + 1e-12) << p.transpose();
    inside += d < 0;
  }
  EXPECT_GT(inside, 60);  // π/4 / 8 of the sampled volume
}

TEST(ExactEnvironmentTest, OverlappingBoxesUnion) {
  const Vector3d a_lo(0, 0, 0), a_hi(1, 1, 1), b_lo(0.5, 0, 0), b_hi(1.5, 1, 1);
  ExactEnvironment two_parts;
  two_parts.addPart("a", boxMesh(a_lo, a_hi));
  two_parts.addPart("b", boxMesh(b_lo, b_hi));
  ExactEnvironment one_part;  // the same solids as two shells of one mesh
  one_part.addPart("ab", concatenated(boxMesh(a_lo, a_hi), boxMesh(b_lo, b_hi)));
  ASSERT_EQ(two_parts.shellCount(), 2);
  ASSERT_EQ(one_part.shellCount(), 2);
  EXPECT_EQ(one_part.shellPart(1), 0);
  const auto union_distance = [&](const Vector3d& p) {  // the union is the box [0, 1.5]×[0, 1]²
    return analyticBox(p, Vector3d(0, 0, 0), Vector3d(1.5, 1, 1));
  };
  int part = -2;
  // In A only, nearest surface point not in B: exact.
  EXPECT_NEAR(two_parts.signedDistance(Vector3d(0.25, 0.5, 0.5), &part), -0.25, 1e-15);
  EXPECT_EQ(part, 0);
  // In both: the deeper shell (B, 0.4 to its face x = 0.5) is a lower bound of the union's 0.5.
  const Vector3d both(0.9, 0.5, 0.5);
  EXPECT_NEAR(two_parts.signedDistance(both, &part), -0.4, 1e-15);
  EXPECT_EQ(part, 1);
  EXPECT_NEAR(union_distance(both), -0.5, 1e-15);
  EXPECT_NEAR(one_part.signedDistance(both), -0.4, 1e-15);
  // Outside: the unsigned distance to the nearer box, which is the union's.
  EXPECT_NEAR(two_parts.signedDistance(Vector3d(1.7, 0.5, 0.5), &part), 0.2, 1e-15);
  EXPECT_EQ(part, 1);
  EXPECT_NEAR(two_parts.signedDistance(Vector3d(0.75, 0.5, 1.1)), 0.1, 1e-15);
  // Random points: outside exact, inside a lower bound of the depth, exact where one box only
  // holds the point.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 2.0);
  int outside = 0, inside = 0, exact_inside = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vector3d p(u(rng), u(rng) - 0.25, u(rng) - 0.25);
    const double d = two_parts.signedDistance(p), expected = union_distance(p);
    ASSERT_EQ(d, one_part.signedDistance(p));
    ASSERT_EQ(d < 0, expected < 0) << p.transpose();
    if (expected >= 0) {
      ASSERT_NEAR(d, expected, 1e-12) << p.transpose();
      ++outside;
      continue;
    }
    ++inside;
    ASSERT_GE(d, expected - 1e-12) << p.transpose();  // depth −d <= the union's depth
    // In one box only, its face inside the other box (x = 1 of A, x = 0.5 of B) is farther than
    // a y or z face (> 0.5 against <= 0.5), so the shell's depth is the union's.
    if ((analyticBox(p, a_lo, a_hi) < 0) != (analyticBox(p, b_lo, b_hi) < 0)) {
      ASSERT_NEAR(d, expected, 1e-12) << p.transpose();
      ++exact_inside;
    }
  }
  EXPECT_GT(outside, 1000);
  EXPECT_GT(inside, 200);  // 1.5 / 2.5³ of the sampled volume
  EXPECT_GT(exact_inside, 50);
}

TEST(ExactEnvironmentTest, OpenShellUsesGeneralizedWindingNumber) {
  augment::TriangleMesh open = boxMesh(Vector3d::Zero(), Vector3d::Ones());
  open.triangles.resize(10);  // drop the last face (x = 1)
  ExactEnvironment env;
  env.addPart("open", open);
  ASSERT_EQ(env.shellCount(), 1);
  EXPECT_FALSE(env.shellClosed(0));
  // The centre sees 5 of the 6 faces: w = 5/6.
  EXPECT_NEAR(env.windingNumber(Vector3d(0.5, 0.5, 0.5), 0), 5.0 / 6.0, 1e-12);
  EXPECT_TRUE(env.inside(Vector3d(0.5, 0.5, 0.5)));
  EXPECT_TRUE(env.inside(Vector3d(0.98, 0.5, 0.5)));
  // Outside its box, 5 cm beyond the hole, the shell is summed (not skipped as a closed one
  // would be): it covers the hole's solid angle, a unit square at 5 cm, 4 asin(1 / (1 + 4·0.05²)).
  const double hole = 4 * std::asin(1 / (1 + 4 * 0.05 * 0.05)) / (4 * std::numbers::pi);
  EXPECT_NEAR(env.windingNumber(Vector3d(1.05, 0.5, 0.5), 0), hole, 1e-12);
  EXPECT_NEAR(hole, 0.455, 1e-3);
  EXPECT_FALSE(env.inside(Vector3d(1.05, 0.5, 0.5)));
  EXPECT_FALSE(env.inside(Vector3d(3, 0.5, 0.5)));
}

TEST(ExactEnvironmentTest, TubeDepthCrossingABoxFace) {
  const ExactEnvironment env = unitCube();
  const double r = 0.01;
  int part = -2;
  // Down through the top face to 3 cm below it: depth radius + 3 cm.
  EXPECT_NEAR(env.tubeDepth(Vector3d(0.5, 0.5, 1.2), Vector3d(0.5, 0.5, 0.97), r, 2.5e-4, &part),
              r + 0.03, 1e-14);
  EXPECT_EQ(part, 0);
  // Across the cube 10 cm under the top face: depth radius + 10 cm along its middle.
  EXPECT_NEAR(env.tubeDepth(Vector3d(-0.2, 0.5, 0.9), Vector3d(1.2, 0.5, 0.9), r), r + 0.1, 1e-14);
  // Clear by 0.3 − r: negative.
  EXPECT_NEAR(env.tubeDepth(Vector3d(-0.5, 0.5, 1.3), Vector3d(1.5, 0.5, 1.3), r), r - 0.3, 1e-14);
}

TEST(ExactEnvironmentTest, TubeDepthErrorIsWithinHalfTheSpacing) {
  const ExactEnvironment env = unitCube();
  // Passing over the edge x = z = 1 at 0.05·√2, nearest at the segment's middle.
  const Vector3d a(1.25, 0.5, 0.85), b(0.85, 0.5, 1.25);
  const double r = 0.1, truth = r - 0.05 * std::sqrt(2.0);
  int checked = 0;
  for (const double spacing : {0.07, 0.03, 0.011, 2.5e-3, 2.5e-4}) {
    const double d = env.tubeDepth(a, b, r, spacing);
    EXPECT_LE(d, truth + 1e-14) << spacing;
    EXPECT_GE(d, truth - spacing / 2) << spacing;
    // The same as evaluating every sample (the Lipschitz skipping changes nothing).
    const long n = static_cast<long>(std::ceil((b - a).norm() / spacing));
    double least = std::numeric_limits<double>::infinity();
    for (long k = 0; k <= n; ++k) {
      least = std::min(least, env.signedDistance(a + (double(k) / double(n)) * (b - a)));
    }
    EXPECT_EQ(d, r - least) << spacing;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
  EXPECT_THROW(env.tubeDepth(a, b, r, 0.0), std::invalid_argument);
}

TEST(ExactEnvironmentTest, BundledEngineBay) {
  const augment::Scene scene = augment::loadScene(sourceDir() / "scenes/engine_bay.json");
  const ExactEnvironment env = ExactEnvironment::fromScene(scene);
  ASSERT_EQ(env.partCount(), 7);
  // assets/meshes/README.md: platform 1, front 5, engine 7, tank 2, alternator 1, pulley 2,
  // hood 3 boxes or cylinders.
  EXPECT_EQ(env.shellCount(), 21);
  for (int s = 0; s < env.shellCount(); ++s) EXPECT_TRUE(env.shellClosed(s)) << s;
  EXPECT_EQ(env.triangleCount(), 484);
  int part = -1;
  // 10 cm under the platform's top face, away from every other part.
  EXPECT_NEAR(env.signedDistance(Vector3d(0, 0.45, -0.1), &part), -0.1, 1e-12);
  EXPECT_EQ(env.partName(part), "platform");
  // 3 cm above the pulley's rim (r 0.07 about x, centre y 0.55, z 0.22; 32 segments).
  const double d = env.signedDistance(Vector3d(0.32, 0.55, 0.22 + 0.1), &part);
  EXPECT_EQ(env.partName(part), "pulley");
  EXPECT_GE(d, 0.03 - 1e-12);
  EXPECT_LE(d, 0.03 + 0.07 * (1 - std::cos(std::numbers::pi / 32)) + 1e-12);
  EXPECT_TRUE(env.inside(Vector3d(0.32, 0.55, 0.22)));
}

}  // namespace
}  // namespace testing_common
