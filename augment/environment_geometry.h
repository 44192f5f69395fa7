// EnvironmentGeometry: the environment's exact geometry for the final acceptance checks, built
// once per scene with FCL. The SDF grid (sdf.h) stays the optimizer's smooth model; this is what
// "accepted" is decided on: the rope as a tube of its real radius and the robot's links against
// the meshes themselves.
//
// Conventions:
// - Every environment mesh is split into closed shells (connected components by shared vertices).
//   The environment is the union of the shells. One FCL BVH (OBBRSS) holds all triangles for
//   distances, a second (AABB) the same for the sphere and capsule collision tests; each shell
//   also keeps its own triangles for inside tests.
// - Signed distance (metres), negative inside: outside every shell it is the exact distance to the
//   nearest triangle (FCL); inside, it is minus the largest, over the shells that contain the
//   point, of the exact distance to that shell's surface. That is the union's depth wherever
//   shells do not overlap near the point, and a lower bound of it where they do.
// - Inside means a generalized winding number >= 1/2 (solid angles, Van Oosterom–Strackee) for a
//   shell whose bounding box holds the point, so open or slightly broken shells still sign sanely.
// - Tube depth of a rope segment a–b of radius r: r − min over the centreline of the signed
//   distance, i.e. how far the tube's surface reaches into the environment (positive: it
//   penetrates; negative: the clearance). Where the centreline stays outside, it is exact (FCL
//   capsule and segment distances); where it enters a shell it is sampled along the centreline
//   every kTubeSampleSpacing, so it is exact to kTubeSampleSpacing / 2 (the signed distance is
//   1-Lipschitz).
// - Thread safety: immutable after construction; const methods may run concurrently (each query
//   builds its own FCL objects and results).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "augment/mesh.h"
#include "augment/scene.h"

namespace augment {

inline constexpr double kTubeSampleSpacing = 5e-4;  // metres along a penetrating centreline
// tubeWithin first tries samples this far apart, which can prove a tube within its allowed depth
inline constexpr double kTubeCertifySpacing = 4e-3;

struct GeometryHit {
  double distance = 0;  // signed distance or tube depth, as the query says (metres)
  int part = -1;        // index into Scene::environment of the nearest part (-1: none)
};

class EnvironmentGeometry {
 public:
  // The scene's environment meshes (world frame).
  explicit EnvironmentGeometry(const Scene& scene);
  EnvironmentGeometry(const std::vector<const TriangleMesh*>& meshes,
                      std::vector<std::string> part_names);
  EnvironmentGeometry(EnvironmentGeometry&&) noexcept;
  EnvironmentGeometry& operator=(EnvironmentGeometry&&) noexcept;
  ~EnvironmentGeometry();

  const std::vector<std::string>& partNames() const;
  std::string partName(int part) const;  // "?" for -1
  int shellCount() const;

  // Exact signed distance of a point (see the header comment).
  GeometryHit signedDistance(const Eigen::Vector3d& p_W) const;
  bool inside(const Eigen::Vector3d& p_W) const;
  // Whether signedDistance(p) < threshold (threshold > 0), without computing the distance: p is
  // inside, or a sphere of that radius at p touches a triangle. `surely_outside` skips the inside
  // test when the caller already knows p is outside every shell.
  bool within(const Eigen::Vector3d& p_W, double threshold, bool surely_outside = false) const;
  // Tube depth of the capsule of `radius` around a–b (positive = penetration).
  GeometryHit tubeDepth(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                        double radius) const;
  // Whether tubeDepth(a, b, radius) <= allowed, cheaper when it is: one FCL collision test with
  // the capsule shrunk by `allowed` and an inside test of the centreline; for a centreline in a
  // shell, samples every kTubeCertifySpacing that prove it (the signed distance is 1-Lipschitz)
  // before tubeDepth's own.
  bool tubeWithin(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius,
                  double allowed) const;

  // Distance between a closed mesh placed at X_WM and the environment: exact when positive
  // (the meshes are apart); when they touch or overlap it is minus the deepest penetration of
  // either mesh's vertices into the other (a lower bound of the overlap, 0 if no vertex is inside).
  // When the distance is at least stop_beyond > 0, the result is some lower bound of it that is
  // itself at least stop_beyond (part −1 when nothing was found within stop_beyond).
  struct MeshModel;  // a mesh prepared for queries (FCL BVH in its own frame)
  std::shared_ptr<const MeshModel> prepare(const TriangleMesh& mesh_M) const;
  GeometryHit meshDistance(const MeshModel& mesh, const Eigen::Isometry3d& X_WM,
                           double stop_beyond) const;

 private:
  GeometryHit outsideTubeDepth(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                               double radius) const;
  GeometryHit sampledTubeDepth(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                               double radius, int part) const;
  GeometryHit lowestAlong(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, int samples,
                          int part) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Bounding box of a prepared mesh in its own frame.
Aabb meshBounds(const EnvironmentGeometry::MeshModel& mesh);

}  // namespace augment
