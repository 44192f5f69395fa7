// Closed triangle meshes of primitive solids, for tests and for the URDF primitives of
// robot_surface.h. Every mesh is one closed shell wound counter-clockwise seen from outside (as
// augment::TriangleMesh requires). The curved solids are inscribed polyhedra: their vertices lie on
// the true surface and every other point of the mesh lies inside it, at most
// radius · (1 − cos(π / segments)) from the true surface (the sagitta); segmentsFor() picks the
// count for a given tolerance.
#pragma once

#include <Eigen/Core>

#include "augment/mesh.h"

namespace testing_common {

// The axis-aligned box [lo, hi]: 8 vertices, 12 triangles.
augment::TriangleMesh boxMesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

// A cylinder about the z axis, centred at the origin, z in [−length/2, length/2], closed by two
// caps (each a fan around its centre): segments·4 triangles.
augment::TriangleMesh cylinderMesh(double radius, double length, int segments);

// A sphere centred at the origin: `rings` bands of latitude (poles on the z axis), `segments`
// vertices per ring.
augment::TriangleMesh sphereMesh(double radius, int rings, int segments);

// The smallest segment count >= min_segments whose sagitta radius · (1 − cos(π / n)) is at most
// `tolerance` (a cylinder's deviation from the true one).
int segmentsFor(double radius, double tolerance, int min_segments = 8);

// A sphere mesh whose every point is within `tolerance` of the true sphere: a sphere's triangles
// span two directions, so their deviation (radius − the triangle's distance to the centre,
// checked on every triangle) is up to twice the sagitta of one; rings and segments grow until it
// fits.
augment::TriangleMesh sphereMeshWithin(double radius, double tolerance);

}  // namespace testing_common
