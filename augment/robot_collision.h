// RobotCollision: the robot's links as closed meshes, checked against the environment's exact
// geometry (EnvironmentGeometry, FCL), and the link surface points that IK keeps clear of it
// (IkClearance, through the SDF grid).
//
// Conventions:
// - A link's collision geometry is its URDF <collision> elements, else its visual ones
//   (RobotModel::collisionGeometry). Meshes load with loadMesh and must be watertight (closed):
//   otherwise inside tests are meaningless, and loading fails with an core::InputError naming the
//   URDF, the link and the mesh. Boxes, cylinders (mesh_shapes.h) and spheres (kPrimitiveSegments
//   sides) become meshes.
// - A link collides when its distance to the environment is below the margin (the scene's
//   robot.collision_margin). Distances are exact while positive; for overlapping meshes the
//   reported depth is the deepest vertex of either mesh inside the other.
// - Only link–environment pairs are checked. Link–link pairs (self-collision) are not, and the
//   rope is not tested against the links that hold it (see solver.h for rope–robot pairs).
// - Clearance points: every vertex of the collision meshes plus samples on their faces at most
//   kClearanceSpacing apart, in the link frame.
// - With the environment's SDF grid, a link whose clearance points all read farther than
//   margin + gridErrorBound + their sampling reach is certified clear without FCL (the proof is at
//   RobotCollision::Impl::gridCertifiesClear); FCL decides every other link.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "augment/environment_geometry.h"
#include "augment/robot.h"
#include "augment/sdf.h"

namespace augment {

inline constexpr int kPrimitiveSegments = 32;
inline constexpr double kClearanceSpacing = 0.04;  // metres between clearance samples

struct LinkCollision {
  std::string link;
  int part = -1;        // Scene::environment index of the nearest part
  double distance = 0;  // metres; negative: the depth of an overlap
  // "right_link_6 inside pulley by 12.0 mm" or "right_link_6 within 3.0 mm of pulley".
  std::string describe(const EnvironmentGeometry& env, double margin) const;
};

class RobotCollision {
 public:
  // Throws core::InputError for a link mesh that is missing, empty or not watertight.
  // `grid`, when given, must be the SDF grid of this same environment (sceneSdf of the scene `env`
  // was built from, within gridErrorBound of its exact distance) and outlive this object. Then
  // collisions() runs FCL only on the links the grid cannot certify clear (robot_collision.cpp):
  // the same result, cheaper.
  RobotCollision(const RobotModel& robot, const EnvironmentGeometry& env,
                 const SignedDistanceField* grid = nullptr);
  RobotCollision(RobotCollision&&) noexcept;
  RobotCollision& operator=(RobotCollision&&) noexcept;
  ~RobotCollision();

  // Every link closer than `margin` at these joints, closest (deepest) first.
  std::vector<LinkCollision> collisions(const std::vector<double>& joints, double margin) const;
  // Per collision geometry (RobotModel::collisionGeometry order): whether the grid certifies it
  // farther than `margin` from the environment, so that collisions() skips its FCL query. All
  // false without a grid.
  std::vector<bool> certifiedClear(const std::vector<double>& joints, double margin) const;
  // The clearance task for IK: the arms' link points against the SDF grid (which must outlive it).
  IkClearance clearance(const SignedDistanceField& sdf, double margin) const;
  const EnvironmentGeometry& environment() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Collision-free IK of one configuration: plain IK from `seed` (with `options`); if a link is
// closer than `margin` to the environment, IK with the clearance task from the same seed, then
// from home and deterministic pseudo-random starts (home moved halfway toward a uniform point in
// the limits), until one reaches the targets collision-free or `attempts` starts ran in all.
// Keeps the first collision-free solution, else the reaching one with the deepest collision
// shallowest. Without a RobotCollision it is plain IK.
struct CollisionFreeIk {
  IkResult ik;
  std::vector<LinkCollision> collisions;  // of the kept solution; empty: collision-free
  int starts = 0;
};
CollisionFreeIk solveIkCollisionFree(const RobotModel& robot, const RobotCollision* collision,
                                     const SignedDistanceField& sdf,
                                     const std::array<Eigen::Vector3d, 2>& targets_W,
                                     const std::vector<double>& seed, double tolerance,
                                     double margin, int attempts, const IkOptions& options = {});

}  // namespace augment
