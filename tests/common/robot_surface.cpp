#include "common/robot_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <stdexcept>

#include "common/primitive_meshes.h"

namespace testing_common {

using augment::TriangleMesh;
using augment::VisualGeometry;

std::vector<Eigen::Vector3d> surfaceSamples(const TriangleMesh& mesh, double spacing) {
  if (!(spacing > 0)) throw std::invalid_argument("surfaceSamples: spacing must be positive");
  std::vector<Eigen::Vector3d> out;
  std::set<std::array<double, 3>> seen;
  const auto emit = [&](const Eigen::Vector3d& p) {
    if (seen.insert({p.x(), p.y(), p.z()}).second) out.push_back(p);
  };
  for (const Eigen::Vector3d& v : mesh.vertices) emit(v);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    // The longest edge a–b, the apex c.
    int k = 0;
    for (int e = 1; e < 3; ++e) {
      const double l2 = (mesh.vertices[t[(e + 1) % 3]] - mesh.vertices[t[e]]).squaredNorm();
      const double best2 = (mesh.vertices[t[(k + 1) % 3]] - mesh.vertices[t[k]]).squaredNorm();
      if (l2 > best2) k = e;
    }
    const Eigen::Vector3d& a = mesh.vertices[t[k]];
    const Eigen::Vector3d& b = mesh.vertices[t[(k + 1) % 3]];
    const Eigen::Vector3d& c = mesh.vertices[t[(k + 2) % 3]];
    const Eigen::Vector3d ab = b - a;
    const double length = ab.norm();
    if (length == 0) continue;  // all three corners coincide
    const Eigen::Vector3d ac = c - a;
    const double height = (ac - (ac.dot(ab) / (length * length)) * ab).norm();
    const long lines = std::max(1L, static_cast<long>(std::ceil(height / spacing)));
    for (long j = 0; j < lines; ++j) {  // line j at height j/lines · height, parallel to a–b
      const double s = static_cast<double>(j) / static_cast<double>(lines);
      const Eigen::Vector3d p = a + s * (c - a), q = b + s * (c - b);
      const long n = std::max(1L, static_cast<long>(std::ceil((1 - s) * length / spacing)));
      for (long i = 0; i < n; ++i)
        emit(p + (static_cast<double>(i) / static_cast<double>(n)) * (q - p));
      emit(q);
    }
  }
  return out;
}

TriangleMesh visualMesh(const VisualGeometry& g) {
  switch (g.kind) {
    case VisualGeometry::Kind::kMesh: {
      TriangleMesh m = augment::loadMesh(g.mesh);
      for (Eigen::Vector3d& v : m.vertices) v = v.cwiseProduct(g.size);
      return m;
    }
    case VisualGeometry::Kind::kBox:
      return boxMesh(-0.5 * g.size, 0.5 * g.size);
    case VisualGeometry::Kind::kCylinder:
      return cylinderMesh(g.size.x(), g.size.y(), segmentsFor(g.size.x(), kPrimitiveTolerance));
    case VisualGeometry::Kind::kSphere:
      return sphereMeshWithin(g.size.x(), kPrimitiveTolerance);
  }
  throw std::logic_error("visualMesh: unknown geometry kind");
}

RobotSurfaceSampler::RobotSurfaceSampler(const augment::RobotModel& robot, double spacing)
    : robot_(&robot) {
  for (const auto& [g, X_WG] : robot.visuals(robot.homeJoints())) {
    Visual v;
    v.link = g.link;
    v.mesh_G = visualMesh(g);
    v.samples_G = surfaceSamples(v.mesh_G, spacing);
    visuals_.push_back(std::move(v));
  }
}

std::vector<LinkSurfaceSample> RobotSurfaceSampler::samples(
    const std::vector<double>& joints) const {
  const auto posed = robot_->visuals(joints);
  if (posed.size() != visuals_.size()) throw std::logic_error("robot visuals changed");
  std::vector<LinkSurfaceSample> out;
  out.reserve(samplesPerState());
  for (size_t i = 0; i < posed.size(); ++i) {
    const Eigen::Isometry3d& X_WG = posed[i].second;
    for (const Eigen::Vector3d& p_G : visuals_[i].samples_G) {
      out.push_back({visuals_[i].link, X_WG * p_G});
    }
  }
  return out;
}

std::vector<std::pair<std::string, TriangleMesh>> RobotSurfaceSampler::linkMeshes(
    const std::vector<double>& joints) const {
  const auto posed = robot_->visuals(joints);
  if (posed.size() != visuals_.size()) throw std::logic_error("robot visuals changed");
  std::vector<std::pair<std::string, TriangleMesh>> out;
  for (size_t i = 0; i < posed.size(); ++i) {
    out.emplace_back(visuals_[i].link, augment::transformed(visuals_[i].mesh_G, posed[i].second));
  }
  return out;
}

size_t RobotSurfaceSampler::samplesPerState() const {
  size_t n = 0;
  for (const Visual& v : visuals_) n += v.samples_G.size();
  return n;
}

std::vector<LinkSurfaceSample> robotSurfaceSamples(const augment::RobotModel& robot,
                                                   const std::vector<double>& joints,
                                                   double spacing) {
  return RobotSurfaceSampler(robot, spacing).samples(joints);
}

}  // namespace testing_common
