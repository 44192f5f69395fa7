// The sphere and capsule queries with closed-form bounding volumes, and the collision test on an
// AABB hierarchy, against FCL's own public fcl::distance and fcl::collide (which fit the volumes
// themselves), on random capsules, segments, spheres and points around rotated boxes and
// cylinders: the same distances to the bit apart, the same verdicts. Also that each closed-form
// volume holds its capsule.
#include "augment/fcl_shape_queries.h"

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <random>

#include "augment/mesh_shapes.h"

namespace augment {
namespace {

template <typename Hierarchy = TriangleBvh>
Hierarchy bvhOf(const TriangleMesh& mesh) {
  Hierarchy bvh;
  std::vector<fcl::Triangle> tris;
  for (const Eigen::Vector3i& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  bvh.beginModel(static_cast<int>(tris.size()), static_cast<int>(mesh.vertices.size()));
  bvh.addSubModel(mesh.vertices, tris);
  bvh.endModel();
  return bvh;
}

// Two tilted boxes and a slanted cylinder, about half a metre across.
TriangleMesh parts() {
  TriangleMesh mesh;
  addBox(mesh, {0, 0, 0}, {0.15, 0.1, 0.05}, rotationZ(0.4) * rotationX(0.2));
  addBox(mesh, {0.3, 0.05, 0.1}, {0.05, 0.2, 0.02}, rotationZ(-0.7));
  addCylinder(mesh, {-0.25, -0.1, 0}, {-0.2, 0.15, 0.2}, 0.04);
  return mesh;
}

std::unique_ptr<fcl::CollisionGeometryd> fclShape(const CapsuleQuery& c) {
  const double length = (c.b - c.a).norm();
  if (length < 1e-12) return std::make_unique<fcl::Sphered>(c.radius);
  return std::make_unique<fcl::Capsuled>(c.radius, length);
}

// Three draws in order (the order of a constructor's arguments is the compiler's choice).
Eigen::Vector3d draw3(std::uniform_real_distribution<double>& d, std::mt19937_64& rng) {
  const double x = d(rng), y = d(rng), z = d(rng);
  return {x, y, z};
}

// Random queries centred within the parts' reach: a quarter of them spheres (a = b), a tenth of
// those points (radius 0); radii up to 3 cm, segments up to 6 cm.
std::vector<CapsuleQuery> queries(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> place(-0.4, 0.4), unit(-1, 1), u01(0, 1);
  std::vector<CapsuleQuery> out;
  for (int i = 0; i < n; ++i) {
    CapsuleQuery c;
    c.a = draw3(place, rng).cwiseProduct(Eigen::Vector3d(1, 0.75, 0.5));
    const Eigen::Vector3d direction = draw3(unit, rng).normalized();
    c.b = i % 4 == 0 ? c.a : Eigen::Vector3d(c.a + 0.06 * u01(rng) * direction);
    c.radius = i % 40 == 0 ? 0.0 : 0.03 * u01(rng);
    out.push_back(c);
  }
  return out;
}

TEST(FclShapeQueries, DistancesAndVerdictsAreFclsOwn) {
  const TriangleMesh mesh = parts();
  const TriangleBvh bvh = bvhOf(mesh);
  const TriangleAabbBvh boxes = bvhOf<TriangleAabbBvh>(mesh);
  int colliding = 0, near = 0, far = 0, spheres = 0;
  for (const CapsuleQuery& c : queries(3000, 7)) {
    const auto shape = fclShape(c);
    const fcl::Transform3d X = capsulePose(c.a, c.b);
    fcl::DistanceRequestd distance_request;
    fcl::DistanceResultd expected;
    fcl::distance(shape.get(), X, &bvh, fcl::Transform3d::Identity(), distance_request, expected);
    fcl::CollisionRequestd collision_request;
    fcl::CollisionResultd contact;
    const bool collides = fcl::collide(shape.get(), X, &bvh, fcl::Transform3d::Identity(),
                                       collision_request, contact) > 0;

    const BvhDistance got = distanceToBvh(bvh, c);
    // Apart, the minimum is exact. In contact FCL stops at the first touching triangle: a capsule
    // reports GJK's -1 there, and a sphere nothing at all (FCL 0.7's sphere–triangle distance with
    // nearest points leaves the distance unset when they touch; either path then reads an
    // uninitialized value, so there is nothing to compare).
    if (!collides) {
      ASSERT_EQ(got.distance, expected.min_distance)
          << "a " << c.a.transpose() << " b " << c.b.transpose() << " r " << c.radius;
    } else if (c.a != c.b) {
      ASSERT_LE(got.distance, 0) << "a " << c.a.transpose() << " b " << c.b.transpose();
      ASSERT_LE(expected.min_distance, 0) << "a " << c.a.transpose() << " b " << c.b.transpose();
    }
    ASSERT_EQ(collidesWithBvh(boxes, c), collides)
        << "a " << c.a.transpose() << " b " << c.b.transpose() << " r " << c.radius;
    ASSERT_GE(got.triangle, 0);
    ASSERT_LT(got.triangle, static_cast<int>(mesh.triangles.size()));
    colliding += collides;
    near += !collides && expected.min_distance < 0.01;
    far += expected.min_distance >= 0.01;
    spheres += c.a == c.b;
  }
  std::printf("3000 queries: %d in contact, %d within 1 cm, %d farther\n", colliding, near, far);
  // Every kind of answer, in numbers: a property that held on no case would prove nothing.
  EXPECT_GE(colliding, 200);
  EXPECT_GE(near, 100);
  EXPECT_GE(far, 1000);
  EXPECT_EQ(spheres, 750);
}

TEST(FclShapeQueries, EachVolumeHoldsItsCapsule) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  int checked = 0;
  for (const CapsuleQuery& c : queries(200, 11)) {
    const fcl::OBBRSSd v = capsuleVolume(c);
    if (c.radius == 0) continue;  // FCL's contain() is strict: nothing is inside a radius of 0
    // Surface points: a point of the segment plus radius times a unit direction, pulled in by a
    // part in 10⁹ so that rounding cannot put a true surface point outside.
    for (int k = 0; k < 50; ++k) {
      const double s = 0.5 * (unit(rng) + 1);
      const Eigen::Vector3d d = draw3(unit, rng).normalized();
      const Eigen::Vector3d p = c.a + s * (c.b - c.a) + c.radius * (1 - 1e-9) * d;
      ASSERT_TRUE(v.obb.contain(p)) << p.transpose();
      ASSERT_TRUE(v.rss.contain(p)) << p.transpose();
      ++checked;
    }
    // And tight: a point just beyond the radius, off the segment's middle, is outside the RSS.
    const Eigen::Vector3d side = v.rss.axis.col(1);
    EXPECT_FALSE(v.rss.contain(0.5 * (c.a + c.b) + (c.radius + 1e-6) * side));
  }
  EXPECT_EQ(checked, 195 * 50);  // 5 of the 200 have radius 0
}

}  // namespace
}  // namespace augment
