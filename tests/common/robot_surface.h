// Points on the robot's surface, for checking the robot against the environment with the exact
// oracle (exact_geometry.h).
//
// Terms:
// - visual: one <visual> geometry of a URDF link, as augment::RobotModel::visuals() lists it with
//   its world pose X_WG at given joints. Meshes are read with augment::loadMesh and scaled by the
//   URDF scale; primitives are built here (primitive_meshes.h): boxes exactly, cylinders and
//   spheres as inscribed polyhedra within kPrimitiveTolerance of the true surface.
// - surfaceSamples(mesh, h): the mesh's vertices plus, on every triangle, a grid of spacing h:
//   lines parallel to its longest edge, at most h apart from that edge up to the opposite corner,
//   each sampled at most h apart from end to end (ends included). Deterministic; exact duplicates
//   (shared corners) are dropped. The density is about one sample per h² of area (slivers get one
//   row), and every point of every triangle is within (√5/2)·h ≈ 1.12 h of a sample: it projects
//   onto the line below it (at most h down, inside that line's segment because both angles at the
//   longest edge are at most 90°), whose samples are at most h apart.
// - RobotSurfaceSampler: the samples of every visual, computed once in the geometry frame G, then
//   moved to the world frame W by X_WG for each joint vector.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "augment/mesh.h"
#include "augment/robot.h"

namespace testing_common {

constexpr double kPrimitiveTolerance = 1e-4;  // metres: the sagitta of curved primitives

struct LinkSurfaceSample {
  std::string link;
  Eigen::Vector3d p_W;
};

// Throws std::invalid_argument for spacing <= 0.
std::vector<Eigen::Vector3d> surfaceSamples(const augment::TriangleMesh& mesh, double spacing);

// The visual's geometry as a closed mesh in its own frame G (URDF conventions: boxes, cylinders
// along z and spheres centred at the origin). Meshes are loaded from VisualGeometry::mesh.
augment::TriangleMesh visualMesh(const augment::VisualGeometry& geometry);

class RobotSurfaceSampler {
 public:
  // Loads every visual of the robot once. `spacing` as in surfaceSamples. Keeps a pointer to
  // `robot`, which must outlive the sampler.
  RobotSurfaceSampler(const augment::RobotModel& robot, double spacing);

  // All samples at `joints` (RobotModel::jointNames() order), world frame.
  std::vector<LinkSurfaceSample> samples(const std::vector<double>& joints) const;
  // Every visual's mesh at `joints` in the world frame, with its link name.
  std::vector<std::pair<std::string, augment::TriangleMesh>> linkMeshes(
      const std::vector<double>& joints) const;
  size_t samplesPerState() const;

 private:
  struct Visual {
    std::string link;
    augment::TriangleMesh mesh_G;
    std::vector<Eigen::Vector3d> samples_G;
  };
  const augment::RobotModel* robot_;
  std::vector<Visual> visuals_;  // in RobotModel::visuals() order
};

// One-shot form of RobotSurfaceSampler (loads the meshes on every call).
std::vector<LinkSurfaceSample> robotSurfaceSamples(const augment::RobotModel& robot,
                                                   const std::vector<double>& joints,
                                                   double spacing);

}  // namespace testing_common
