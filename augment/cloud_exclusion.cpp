#include "augment/cloud_exclusion.h"

#include <cmath>

namespace augment {
namespace {

// Whether the ray p + λ e_z, λ > 0, crosses triangle (a, b, c): the point's (x, y) inside the
// triangle's projection and the crossing above p.
bool rayCrosses(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                const Eigen::Vector3d& c) {
  const auto edge = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    return (v.x() - u.x()) * (p.y() - u.y()) - (v.y() - u.y()) * (p.x() - u.x());
  };
  const double e0 = edge(a, b), e1 = edge(b, c), e2 = edge(c, a);
  if (!((e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0))) return false;
  const Eigen::Vector3d n = (b - a).cross(c - a);
  if (n.z() == 0) return false;
  const double z = a.z() - (n.x() * (p.x() - a.x()) + n.y() * (p.y() - a.y())) / n.z();
  return z > p.z();
}

}  // namespace

CloudExclusion::CloudExclusion(const SignedDistanceField* sdf, double environment_margin,
                               const RobotModel* robot)
    : sdf_(sdf), margin_(environment_margin), robot_(robot) {
  if (robot_ == nullptr) return;
  const std::vector<VisualGeometry> shapes = robot_->collisionGeometry();
  const std::vector<double> home = robot_->homeJoints();
  MeshReads reads;
  const std::vector<Eigen::Isometry3d> poses = robot_->collisionPoses(home);
  const std::array<Eigen::Vector3d, 2> tools = robot_->toolPositions(home);
  for (size_t i = 0; i < shapes.size(); ++i) {
    const int arm = robot_->armOfLink(shapes[i].link);
    if (arm < 0) continue;
    Geometry g;
    g.index = static_cast<int>(i);
    g.shape = shapes[i];
    const Eigen::Vector3d& s = shapes[i].size;
    switch (shapes[i].kind) {
      case VisualGeometry::Kind::kBox:
        g.hi = s / 2;
        break;
      case VisualGeometry::Kind::kCylinder:
        g.hi = Eigen::Vector3d(s.x(), s.x(), s.y() / 2);
        break;
      case VisualGeometry::Kind::kSphere:
        g.hi = Eigen::Vector3d::Constant(s.x());
        break;
      case VisualGeometry::Kind::kMesh: {
        g.mesh = reads.scaled(shapes[i].mesh, s);
        g.lo = g.hi = g.mesh.vertices.empty() ? Eigen::Vector3d::Zero() : g.mesh.vertices[0];
        for (const Eigen::Vector3d& v : g.mesh.vertices) {
          g.lo = g.lo.cwiseMin(v);
          g.hi = g.hi.cwiseMax(v);
        }
        break;
      }
    }
    if (shapes[i].kind != VisualGeometry::Kind::kMesh) g.lo = -g.hi;
    const Eigen::Vector3d tool_G = poses[i].inverse() * tools[arm];
    const bool holds_tool =
        (tool_G.array() >= g.lo.array()).all() && (tool_G.array() <= g.hi.array()).all();
    if (holds_tool) grippers_.push_back(std::move(g));
  }
}

bool CloudExclusion::inside(const Geometry& g, const Eigen::Vector3d& p) {
  if ((p.array() < g.lo.array()).any() || (p.array() > g.hi.array()).any()) return false;
  switch (g.shape.kind) {
    case VisualGeometry::Kind::kBox:
      return true;
    case VisualGeometry::Kind::kCylinder:
      return p.head<2>().norm() <= g.shape.size.x();
    case VisualGeometry::Kind::kSphere:
      return p.norm() <= g.shape.size.x();
    case VisualGeometry::Kind::kMesh: {
      int crossings = 0;
      for (const Eigen::Vector3i& t : g.mesh.triangles)
        crossings +=
            rayCrosses(p, g.mesh.vertices[t[0]], g.mesh.vertices[t[1]], g.mesh.vertices[t[2]]);
      return crossings % 2 == 1;
    }
  }
  return false;
}

std::function<bool(const Eigen::Vector3d&)> CloudExclusion::forState(
    const std::vector<double>& joints) const {
  std::vector<Eigen::Isometry3d> X_GW;
  if (robot_ != nullptr && !grippers_.empty()) {
    const std::vector<Eigen::Isometry3d> poses = robot_->collisionPoses(joints);
    for (const Geometry& g : grippers_) X_GW.push_back(poses[g.index].inverse());
  }
  return [this, X_GW](const Eigen::Vector3d& p_W) {
    if (sdf_ != nullptr && sdf_->value(p_W) < -margin_) return true;
    for (size_t i = 0; i < grippers_.size(); ++i)
      if (inside(grippers_[i], X_GW[i] * p_W)) return true;
    return false;
  };
}

}  // namespace augment
