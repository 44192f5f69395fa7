#include "augment/mesh_shapes.h"

#include <algorithm>
#include <cmath>

namespace augment {
namespace {

void addTriangle(TriangleMesh& mesh, int a, int b, int c) {
  mesh.triangles.emplace_back(a, b, c);
}

// Distance of a point to a solid given its per-axis excess q over the solid's half extents
// (the standard box formula, also used for the cylinder in (radial, axial) coordinates).
template <int N>
double distanceFromExcess(const Eigen::Matrix<double, N, 1>& q) {
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

}  // namespace

void addBox(TriangleMesh& mesh, const Eigen::Vector3d& c, const Eigen::Vector3d& h,
            const Eigen::Matrix3d& R) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int k = 0; k < 8; ++k) {  // corner k has sign bits (x, y, z) = (k & 1, k & 2, k & 4)
    const Eigen::Vector3d s((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
    mesh.vertices.push_back(c + R * s.cwiseProduct(h));
  }
  // Faces as quads (counter-clockwise seen from outside), two triangles each.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6},   // -z, +z
                           {0, 1, 5, 4}, {2, 6, 7, 3},   // -y, +y
                           {0, 4, 6, 2}, {1, 3, 7, 5}};  // -x, +x
  for (const auto& q : quads) {
    addTriangle(mesh, base + q[0], base + q[1], base + q[2]);
    addTriangle(mesh, base + q[0], base + q[2], base + q[3]);
  }
}

void addBoxMinMax(TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  addBox(mesh, 0.5 * (lo + hi), 0.5 * (hi - lo));
}

void addCylinder(TriangleMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 double radius) {
  const Eigen::Vector3d axis = (b - a).normalized();
  const Eigen::Vector3d u = axis.unitOrthogonal();
  const Eigen::Vector3d v = axis.cross(u);  // (u, v, axis) is right-handed
  const int base = static_cast<int>(mesh.vertices.size());
  for (int end = 0; end < 2; ++end) {
    const Eigen::Vector3d& centre = end == 0 ? a : b;
    for (int s = 0; s < kCylinderSegments; ++s) {
      const double phi = 2.0 * M_PI * s / kCylinderSegments;
      mesh.vertices.push_back(centre + radius * (std::cos(phi) * u + std::sin(phi) * v));
    }
  }
  const int ca = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(a);
  mesh.vertices.push_back(b);
  const int cb = ca + 1;
  const int n = kCylinderSegments;
  for (int s = 0; s < n; ++s) {
    const int s1 = (s + 1) % n;
    const int a0 = base + s, a1 = base + s1, b0 = base + n + s, b1 = base + n + s1;
    addTriangle(mesh, a0, a1, b1);  // side, normal pointing away from the axis
    addTriangle(mesh, a0, b1, b0);
    addTriangle(mesh, ca, a1, a0);  // cap at a, normal -axis
    addTriangle(mesh, cb, b0, b1);  // cap at b, normal +axis
  }
}

void addSolid(TriangleMesh& mesh, const BoxSolid& box) {
  addBox(mesh, box.centre, box.half, box.R);
}

void addSolid(TriangleMesh& mesh, const CylinderSolid& cylinder) {
  addCylinder(mesh, cylinder.a, cylinder.b, cylinder.radius);
}

double signedDistance(const BoxSolid& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = box.R.transpose() * (p - box.centre);
  return distanceFromExcess<3>(local.cwiseAbs() - box.half);
}

double signedDistance(const CylinderSolid& cylinder, const Eigen::Vector3d& p) {
  const Eigen::Vector3d axis = cylinder.b - cylinder.a;
  const double length = axis.norm();
  const Eigen::Vector3d dir = axis / length;
  const double t = (p - cylinder.a).dot(dir);
  const double radial = (p - cylinder.a - t * dir).norm();
  const Eigen::Vector2d q(radial - cylinder.radius, std::abs(t - 0.5 * length) - 0.5 * length);
  return distanceFromExcess<2>(q);
}

Eigen::Matrix3d rotationZ(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
}

Eigen::Matrix3d rotationX(double roll) {
  return Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).matrix();
}

}  // namespace augment
