// FCL queries of one sphere or capsule against a triangle BVH (OBBRSS), given the shape's exact
// bounding volume. fcl::distance and fcl::collide fit an OBBRSS around the shape at every call,
// from its bound vertices by a covariance and its eigenvectors (FCL 0.7 has closed forms only
// for AABB and OBB volumes); for a sphere or a capsule the tight volume is known in closed form.
//
// Conventions:
// - The BVH is in the world frame (identity pose).
// - The shape is the capsule of `radius` around the segment a–b, a sphere when a = b: FCL's
//   Capsule (along its local z, centred on its pose) or Sphere, posed as capsulePose(a, b).
// - An AABB hierarchy's shape volume is FCL's own closed form.
// - The traversal and narrow phase are those of fcl::distance / fcl::collide with default
//   requests (libccd's GJK), so the answers are theirs: the same minimum distance and the same
//   verdict. Fewer bounding-volume pairs are opened; the nearest triangle may differ only where
//   two triangles are exactly as near.
#pragma once

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/AABB.h>
#include <fcl/math/bv/OBBRSS.h>

#include <Eigen/Core>

namespace augment {

using TriangleBvh = fcl::BVHModel<fcl::OBBRSSd>;
// For collision tests only: FCL's distance traversals need RSS volumes, its collision traversals
// do not, and an AABB overlap test is a few comparisons where an OBB one is a separating-axis test.
using TriangleAabbBvh = fcl::BVHModel<fcl::AABBd>;

// A capsule of `radius` around a–b; a sphere of `radius` at a when a = b (within 1e-12 m).
struct CapsuleQuery {
  Eigen::Vector3d a, b;
  double radius = 0;
};

// FCL's pose of the capsule: its centre at the midpoint, its z axis along b − a.
fcl::Transform3d capsulePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// The capsule's tight bounding volumes: the OBB its box, the RSS its segment swept by its radius.
fcl::OBBRSSd capsuleVolume(const CapsuleQuery& capsule);

// FCL's min_distance: exact while the capsule is apart; on contact at most 0 for a capsule, and
// undefined for a sphere of radius > 0 (FCL 0.7's sphere–triangle distance with nearest points,
// which its leaf test asks for, leaves the distance unset when they touch; a point, radius 0,
// touches a triangle only when exactly on it).
struct BvhDistance {
  double distance = 0;
  int triangle = -1;  // the nearest triangle of the BVH
};
BvhDistance distanceToBvh(const TriangleBvh& bvh, const CapsuleQuery& capsule);

// Whether the capsule touches a triangle of the BVH.
bool collidesWithBvh(const TriangleAabbBvh& bvh, const CapsuleQuery& capsule);

}  // namespace augment
