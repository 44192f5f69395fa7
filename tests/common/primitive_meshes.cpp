#include "common/primitive_meshes.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/exact_geometry.h"

namespace testing_common {

using augment::TriangleMesh;

TriangleMesh boxMesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) {  // bit 0: x, bit 1: y, bit 2: z
    m.vertices.emplace_back((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                            (k & 4) ? hi.z() : lo.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

TriangleMesh cylinderMesh(double radius, double length, int segments) {
  if (segments < 3) throw std::invalid_argument("cylinderMesh: fewer than 3 segments");
  TriangleMesh m;
  const double h = length / 2;
  for (int i = 0; i < segments; ++i) {  // bottom ring 2i, top ring 2i + 1
    const double t = 2 * std::numbers::pi * i / segments;
    m.vertices.emplace_back(radius * std::cos(t), radius * std::sin(t), -h);
    m.vertices.emplace_back(radius * std::cos(t), radius * std::sin(t), h);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -h);
  m.vertices.emplace_back(0, 0, h);
  const int top = bottom + 1;
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    m.triangles.emplace_back(b0, b1, t1);
    m.triangles.emplace_back(b0, t1, t0);
    m.triangles.emplace_back(top, t0, t1);
    m.triangles.emplace_back(bottom, b1, b0);
  }
  return m;
}

TriangleMesh sphereMesh(double radius, int rings, int segments) {
  if (rings < 2 || segments < 3) throw std::invalid_argument("sphereMesh: too few rings/segments");
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, radius);  // north pole, 0
  for (int k = 1; k < rings; ++k) {       // ring k: vertices 1 + (k − 1)·segments + i
    const double polar = std::numbers::pi * k / rings;
    for (int i = 0; i < segments; ++i) {
      const double t = 2 * std::numbers::pi * i / segments;
      m.vertices.emplace_back(radius * std::sin(polar) * std::cos(t),
                              radius * std::sin(polar) * std::sin(t), radius * std::cos(polar));
    }
  }
  const int south = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -radius);
  const auto ring = [&](int k, int i) { return 1 + (k - 1) * segments + i % segments; };
  for (int i = 0; i < segments; ++i) {
    m.triangles.emplace_back(0, ring(1, i), ring(1, i + 1));
    for (int k = 1; k + 1 < rings; ++k) {
      m.triangles.emplace_back(ring(k, i), ring(k + 1, i), ring(k + 1, i + 1));
      m.triangles.emplace_back(ring(k, i), ring(k + 1, i + 1), ring(k, i + 1));
    }
    m.triangles.emplace_back(south, ring(rings - 1, i + 1), ring(rings - 1, i));
  }
  return m;
}

int segmentsFor(double radius, double tolerance, int min_segments) {
  if (!(radius >= 0 && tolerance > 0 && std::isfinite(radius))) {
    throw std::invalid_argument("segmentsFor: needs a finite radius and a positive tolerance");
  }
  int n = std::max(3, min_segments);
  while (radius * (1 - std::cos(std::numbers::pi / n)) > tolerance) ++n;
  return n;
}

TriangleMesh sphereMeshWithin(double radius, double tolerance) {
  for (int n = segmentsFor(radius, tolerance / 2);; n += 2) {
    TriangleMesh m = sphereMesh(radius, (n + 1) / 2, n);
    double deviation = 0;
    for (const Eigen::Vector3i& t : m.triangles) {
      const Eigen::Vector3d q = closestPointOnTriangle(Eigen::Vector3d::Zero(), m.vertices[t[0]],
                                                       m.vertices[t[1]], m.vertices[t[2]]);
      deviation = std::max(deviation, radius - q.norm());
    }
    if (deviation <= tolerance) return m;
  }
}

}  // namespace testing_common
