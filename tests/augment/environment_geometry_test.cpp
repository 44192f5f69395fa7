// EnvironmentGeometry (FCL) against analytic answers for boxes: signed distances, inside tests,
// tube depths and mesh–mesh distances, including two overlapping shells of one part.
#include "augment/environment_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "augment/mesh_shapes.h"

namespace augment {
namespace {

// A unit cube [0, 1]³ as part "cube" and a box [2, 3] × [0, 1] × [0, 1] as part "side".
class EnvironmentGeometryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    addBoxMinMax(cube_, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
    addBoxMinMax(side_, Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(3, 1, 1));
  }
  EnvironmentGeometry geometry() const {
    return EnvironmentGeometry({&cube_, &side_}, {"cube", "side"});
  }
  TriangleMesh cube_, side_;
};

TEST_F(EnvironmentGeometryTest, SignedDistanceToFacesEdgesAndCornersIsExact) {
  const EnvironmentGeometry g = geometry();
  EXPECT_EQ(g.shellCount(), 2);
  struct Case {
    Eigen::Vector3d p;
    double expected;
    const char* part;
  };
  const Case cases[] = {
      {{0.5, 0.5, 1.2}, 0.2, "cube"},                   // above the top face
      {{1.3, 1.4, 0.5}, std::hypot(0.3, 0.4), "cube"},  // beside a vertical edge
      {{-0.1, -0.2, -0.2}, 0.3, "cube"},                // beyond a corner
      {{0.5, 0.5, 0.9}, -0.1, "cube"},                  // inside, near the top
      {{0.5, 0.5, 0.5}, -0.5, "cube"},                  // at the centre
      {{1.6, 0.5, 0.5}, 0.4, "side"},                   // nearer the other part
      {{2.5, 0.5, 0.95}, -0.05, "side"},
  };
  for (const Case& c : cases) {
    const GeometryHit hit = g.signedDistance(c.p);
    EXPECT_NEAR(hit.distance, c.expected, 1e-9) << c.p.transpose();
    EXPECT_EQ(g.partName(hit.part), c.part) << c.p.transpose();
    EXPECT_EQ(g.inside(c.p), c.expected < 0) << c.p.transpose();
    EXPECT_EQ(g.within(c.p, 0.25), c.expected < 0.25) << c.p.transpose();
  }
}

TEST_F(EnvironmentGeometryTest, OverlappingShellsOfOnePartAreAUnion) {
  TriangleMesh two;
  addBoxMinMax(two, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  addBoxMinMax(two, Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(1.5, 1, 1));
  const EnvironmentGeometry g({&two}, {"two"});
  EXPECT_EQ(g.shellCount(), 2);
  // Just past the first box's buried face, inside the second: the second's depth is the union's.
  EXPECT_NEAR(g.signedDistance({1.01, 0.5, 0.5}).distance, -0.49, 1e-9);
  // Inside both: the larger of the two shells' depths (0.25 each, to their x faces) is the
  // documented lower bound of the union's depth (0.5, to the y and z faces).
  EXPECT_NEAR(g.signedDistance({0.75, 0.5, 0.5}).distance, -0.25, 1e-9);
  // Just above the union's top, over the buried face at x = 1: outside.
  EXPECT_NEAR(g.signedDistance({1.0, 0.5, 1.1}).distance, 0.1, 1e-9);
  EXPECT_FALSE(g.inside({1.6, 0.5, 0.5}));
}

TEST_F(EnvironmentGeometryTest, TubeDepthOfSegmentsOutsideAndCrossingAFace) {
  const EnvironmentGeometry g = geometry();
  const double r = 0.01;
  // A horizontal segment 4 mm above the top face: the tube reaches 6 mm in.
  const GeometryHit above = g.tubeDepth({0.2, 0.5, 1.004}, {0.8, 0.5, 1.004}, r);
  EXPECT_NEAR(above.distance, 0.006, 1e-7);
  EXPECT_EQ(g.partName(above.part), "cube");
  // 3 cm above: 2 cm of clearance.
  EXPECT_NEAR(g.tubeDepth({0.2, 0.5, 1.03}, {0.8, 0.5, 1.03}, r).distance, -0.02, 1e-7);
  // A segment sloping from 1 cm above the top to 2 cm inside: depth r + 0.02, to the sampling
  // bound (half the sample spacing).
  const GeometryHit crossing = g.tubeDepth({0.2, 0.5, 1.01}, {0.5, 0.5, 0.98}, r);
  EXPECT_NEAR(crossing.distance, r + 0.02, 0.5 * kTubeSampleSpacing + 1e-9);
  // A segment entirely inside, 5 cm under the top face: depth r + 0.05.
  EXPECT_NEAR(g.tubeDepth({0.3, 0.5, 0.95}, {0.6, 0.5, 0.95}, r).distance, r + 0.05,
              0.5 * kTubeSampleSpacing + 1e-9);
  // tubeWithin agrees with tubeDepth on both sides of the allowed depth.
  EXPECT_TRUE(g.tubeWithin({0.2, 0.5, 1.004}, {0.8, 0.5, 1.004}, r, 0.0065));
  EXPECT_FALSE(g.tubeWithin({0.2, 0.5, 1.004}, {0.8, 0.5, 1.004}, r, 0.0055));
  EXPECT_FALSE(g.tubeWithin({0.3, 0.5, 0.95}, {0.6, 0.5, 0.95}, r, 0.003));
  EXPECT_TRUE(g.tubeWithin({0.2, 0.5, 1.03}, {0.8, 0.5, 1.03}, r, 0.0));
}

// tubeWithin's shortcuts (the shrunk capsule, the exact outside depth, the coarse Lipschitz
// certificate) against the definition, tubeDepth <= allowed, on random rope-sized segments near
// and into two overlapping shells.
TEST_F(EnvironmentGeometryTest, TubeWithinIsTubeDepthAgainstTheAllowedDepth) {
  TriangleMesh two;
  addBoxMinMax(two, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.2, 0.2, 0.1));
  addBox(two, Eigen::Vector3d(0.2, 0.1, 0.08), Eigen::Vector3d(0.08, 0.05, 0.03), rotationZ(0.5));
  const EnvironmentGeometry g({&two}, {"two"});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(-0.02, 0.32), y(-0.02, 0.22), z(0.06, 0.14);
  std::uniform_real_distribution<double> unit(-1, 1), allowed_depth(0.0, 0.03);
  const double r = 0.01;
  int within = 0, beyond = 0, centreline_in = 0;
  for (int i = 0; i < 1500; ++i) {
    // One draw per statement: the order of a constructor's arguments is the compiler's choice.
    Eigen::Vector3d a, step;
    a.x() = x(rng);
    a.y() = y(rng);
    a.z() = z(rng);
    for (int k = 0; k < 3; ++k) step[k] = (k == 2 ? 0.3 : 1.0) * unit(rng);
    const Eigen::Vector3d b = a + 0.033 * step.normalized();
    const double allowed = allowed_depth(rng);
    const double depth = g.tubeDepth(a, b, r).distance;
    ASSERT_EQ(g.tubeWithin(a, b, r, allowed), depth <= allowed)
        << a.transpose() << " – " << b.transpose() << " depth " << depth << " allowed " << allowed;
    (depth <= allowed ? within : beyond) += 1;
    centreline_in += depth > r;
  }
  EXPECT_GE(within, 300);
  EXPECT_GE(beyond, 300);
  EXPECT_GE(centreline_in, 200);  // where the certificate or the sampling decides
}

TEST_F(EnvironmentGeometryTest, MeshDistanceIsExactApartAndADepthWhenOverlapping) {
  const EnvironmentGeometry g = geometry();
  TriangleMesh small;
  addBoxMinMax(small, Eigen::Vector3d(-0.05, -0.05, -0.05), Eigen::Vector3d(0.05, 0.05, 0.05));
  const auto model = g.prepare(small);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, 0.5, 1.25);  // 0.2 above the cube's top
  GeometryHit hit = g.meshDistance(*model, X, 1.0);
  EXPECT_NEAR(hit.distance, 0.2, 1e-7);
  EXPECT_EQ(g.partName(hit.part), "cube");
  // Far beyond stop_beyond: the bounding-box gap comes back, a lower bound.
  hit = g.meshDistance(*model, X, 0.01);
  EXPECT_GT(hit.distance, 0.01);
  EXPECT_LE(hit.distance, 0.2 + 1e-9);
  // Sunk 3 cm into the top face: its lowest vertices are 3 cm deep.
  X.translation() = Eigen::Vector3d(0.5, 0.5, 1.02);
  hit = g.meshDistance(*model, X, 1.0);
  EXPECT_NEAR(hit.distance, -0.03, 1e-9);
  EXPECT_EQ(g.partName(hit.part), "cube");
  // A thin plate through the side box's corner: the side's corner vertex is inside the plate.
  TriangleMesh plate;
  addBoxMinMax(plate, Eigen::Vector3d(-0.3, -0.3, -0.01), Eigen::Vector3d(0.3, 0.3, 0.01));
  X.translation() = Eigen::Vector3d(2.0, 0.0, 1.0);
  hit = g.meshDistance(*g.prepare(plate), X, 1.0);
  EXPECT_LT(hit.distance, 0.0);
  EXPECT_EQ(g.partName(hit.part), "side");
}

}  // namespace
}  // namespace augment
