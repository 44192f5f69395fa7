// FCL's mesh–shape traversals with the shape's closed-form bounding volume (fcl_shape_queries.h).
// The nodes are filled as FCL's own initialize() fills them, except for the volume.
#include "augment/fcl_shape_queries.h"

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/geometry/shape/utility.h>
#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/collision_result.h>
#include <fcl/narrowphase/detail/gjk_solver_libccd.h>
#include <fcl/narrowphase/detail/traversal/collision/mesh_shape_collision_traversal_node.h>
#include <fcl/narrowphase/detail/traversal/collision_node.h>
#include <fcl/narrowphase/detail/traversal/distance/mesh_shape_distance_traversal_node.h>
#include <fcl/narrowphase/distance_request.h>
#include <fcl/narrowphase/distance_result.h>

#include <Eigen/Geometry>

namespace augment {
namespace {

using Solver = fcl::detail::GJKSolver_libccd<double>;
constexpr double kDegenerate = 1e-12;  // a segment shorter than this is a sphere

// What FCL's initialize() sets on a mesh–shape node, with the shape's volume given.
template <typename Node, typename Hierarchy, typename Shape, typename Volume>
void placeOnBvh(Node& node, const Hierarchy& bvh, const Shape& shape, const fcl::Transform3d& X,
                const Solver& solver, const Volume& volume) {
  node.model1 = &bvh;
  node.tf1 = fcl::Transform3d::Identity();
  node.model2 = &shape;
  node.tf2 = X;
  node.nsolver = &solver;
  node.model2_bv = volume;
  node.vertices = bvh.vertices;
  node.tri_indices = bvh.tri_indices;
}

template <typename Shape>
BvhDistance distanceTo(const TriangleBvh& bvh, const Shape& shape, const fcl::Transform3d& X,
                       const fcl::OBBRSSd& volume) {
  const fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  Solver solver;
  solver.distance_tolerance = request.distance_tolerance;  // as fcl::distance sets it
  fcl::detail::MeshShapeDistanceTraversalNodeOBBRSS<Shape, Solver> node;
  placeOnBvh(node, bvh, shape, X, solver, volume);
  node.request = request;
  node.result = &result;
  fcl::detail::distance(&node);
  return {result.min_distance, static_cast<int>(result.b1)};
}

template <typename Shape>
bool collidesWith(const TriangleAabbBvh& bvh, const Shape& shape, const fcl::Transform3d& X) {
  const fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  Solver solver;
  solver.collision_tolerance = request.gjk_tolerance;  // as fcl::collide sets it
  fcl::AABBd volume;
  fcl::computeBV(shape, X, volume);  // closed form for AABBs
  fcl::detail::MeshShapeCollisionTraversalNode<fcl::AABBd, Shape, Solver> node;
  placeOnBvh(node, bvh, shape, X, solver, volume);
  node.request = request;
  node.result = &result;
  node.cost_density = bvh.cost_density * shape.cost_density;
  fcl::detail::collide(&node);
  return result.numContacts() > 0;
}

bool degenerate(const CapsuleQuery& c) {
  return (c.b - c.a).norm() < kDegenerate;
}

// f(shape, pose) with FCL's Sphere for a degenerate segment, else its Capsule.
template <typename F>
auto onShape(const CapsuleQuery& c, F&& f) {
  const fcl::Transform3d X = capsulePose(c.a, c.b);
  if (degenerate(c)) return f(fcl::Sphered(c.radius), X);
  return f(fcl::Capsuled(c.radius, (c.b - c.a).norm()), X);
}

// capsuleVolume for the capsule's pose X = capsulePose(c.a, c.b).
fcl::OBBRSSd volumeAt(const CapsuleQuery& c, const fcl::Transform3d& X) {
  const double half = degenerate(c) ? 0.0 : 0.5 * (c.b - c.a).norm();
  fcl::OBBRSSd v;
  v.obb.axis = X.linear();
  v.obb.To = X.translation();
  v.obb.extent << c.radius, c.radius, half + c.radius;
  // The RSS's rectangle is {To + s axis_0 + t axis_1 : s in [0, l_0], t in [0, l_1]}; here the
  // segment itself (l_1 = 0) along the capsule's z, the axes right-handed (z, x, y).
  v.rss.axis.col(0) = X.linear().col(2);
  v.rss.axis.col(1) = X.linear().col(0);
  v.rss.axis.col(2) = X.linear().col(1);
  v.rss.To = X.translation() - half * X.linear().col(2);
  v.rss.l[0] = 2 * half;
  v.rss.l[1] = 0;
  v.rss.r = c.radius;
  return v;
}

}  // namespace

fcl::Transform3d capsulePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (a + b);
  const Eigen::Vector3d axis = b - a;
  if (axis.norm() > 0) {
    X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized())
                     .toRotationMatrix();
  }
  return X;
}

fcl::OBBRSSd capsuleVolume(const CapsuleQuery& c) {
  return volumeAt(c, capsulePose(c.a, c.b));
}

BvhDistance distanceToBvh(const TriangleBvh& bvh, const CapsuleQuery& c) {
  return onShape(c, [&](const auto& shape, const fcl::Transform3d& X) {
    return distanceTo(bvh, shape, X, volumeAt(c, X));
  });
}

bool collidesWithBvh(const TriangleAabbBvh& bvh, const CapsuleQuery& c) {
  return onShape(
      c, [&](const auto& shape, const fcl::Transform3d& X) { return collidesWith(bvh, shape, X); });
}

}  // namespace augment
