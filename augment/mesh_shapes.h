// Mesh shapes: the two solids the engine-bay meshes are made of, oriented boxes and capped
// cylinders, as closed, outward-oriented triangle shells (12 triangles per box, 4 per cylinder
// segment) and as exact signed distances. A part is a union of solids; its mesh holds one shell
// per solid, and shells never share a vertex, so every part passes checkWatertight even where
// shells overlap. Used by tools/gen_engine_bay (the bundled meshes) and the scene generator
// (augment/scene_generator.h), which also needs the distances to keep ropes out of the parts.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "augment/mesh.h"

namespace augment {

constexpr int kCylinderSegments = 32;

// A box with centre `centre`, half extents `half` and orientation R (box axes are R's columns).
struct BoxSolid {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
};

// A closed cylinder whose axis runs from `a` to `b`.
struct CylinderSolid {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::UnitZ();
  double radius = 0;
};

void addBox(TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
            const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity());
// Axis-aligned box from its min and max corners.
void addBoxMinMax(TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
// Caps are fans around a centre vertex; the side has kCylinderSegments quads.
void addCylinder(TriangleMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 double radius);

void addSolid(TriangleMesh& mesh, const BoxSolid& box);
void addSolid(TriangleMesh& mesh, const CylinderSolid& cylinder);

// Signed distance from p to the solid's surface (negative inside), exact for the ideal solid; the
// meshed cylinder is an inscribed 32-gon, at most 0.5% of the radius inside it.
double signedDistance(const BoxSolid& box, const Eigen::Vector3d& p);
double signedDistance(const CylinderSolid& cylinder, const Eigen::Vector3d& p);

Eigen::Matrix3d rotationZ(double yaw);
Eigen::Matrix3d rotationX(double roll);

}  // namespace augment
