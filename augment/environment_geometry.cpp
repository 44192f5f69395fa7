// EnvironmentGeometry: FCL BVHs of the environment's shells and the exact queries of
// environment_geometry.h.
#include "augment/environment_geometry.h"

#include <fcl/narrowphase/distance.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "augment/fcl_shape_queries.h"

namespace augment {

namespace {

// Every query passes geometries and poses to FCL directly, not CollisionObjects: an FCL
// CollisionObject's constructor recomputes its geometry's local bounding box, which for the
// environment's BVH is a pass over all its vertices per query (and a write into the shared BVH
// from every thread). The queries themselves are the same: FCL's CollisionObject overloads forward
// to these. Sphere and capsule queries give FCL their bounding volume (fcl_shape_queries.h).
using Bvh = TriangleBvh;

template <typename Hierarchy = Bvh>
std::shared_ptr<Hierarchy> makeBvh(const std::vector<Eigen::Vector3d>& vertices,
                                   const std::vector<Eigen::Vector3i>& triangles) {
  auto bvh = std::make_shared<Hierarchy>();
  std::vector<fcl::Triangle> tris;
  tris.reserve(triangles.size());
  for (const Eigen::Vector3i& t : triangles) tris.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(vertices.size()));
  bvh->addSubModel(vertices, tris);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

// Solid angle of triangle abc seen from the origin (Van Oosterom–Strackee), signed by orientation.
double solidAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
  return 2.0 * std::atan2(numerator, denominator);
}

// Generalized winding number of a triangle set around p (Σ solid angles / 4π).
double windingNumber(const std::vector<Eigen::Vector3d>& vertices,
                     const std::vector<Eigen::Vector3i>& triangles, const Eigen::Vector3d& p) {
  double omega = 0;
  for (const Eigen::Vector3i& t : triangles) {
    omega += solidAngle(vertices[t[0]] - p, vertices[t[1]] - p, vertices[t[2]] - p);
  }
  return omega / (4 * M_PI);
}

bool insideBox(const Aabb& box, const Eigen::Vector3d& p) {
  return (p.array() >= box.min.array()).all() && (p.array() <= box.max.array()).all();
}

double boxDistance(const Aabb& a, const Aabb& b) {
  const Eigen::Vector3d gap =
      (a.min - b.max).cwiseMax(b.min - a.max).cwiseMax(Eigen::Vector3d::Zero());
  return gap.norm();
}

// Connected components of a triangle mesh by shared vertex indices (union–find).
std::vector<std::vector<int>> shellsOf(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const Eigen::Vector3i& t : mesh.triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::vector<int> shell_of_root(mesh.vertices.size(), -1);
  std::vector<std::vector<int>> shells;
  for (int i = 0; i < static_cast<int>(mesh.triangles.size()); ++i) {
    const int root = find(mesh.triangles[i][0]);
    if (shell_of_root[root] < 0) {
      shell_of_root[root] = static_cast<int>(shells.size());
      shells.emplace_back();
    }
    shells[shell_of_root[root]].push_back(i);
  }
  return shells;
}

}  // namespace

struct EnvironmentGeometry::MeshModel {
  std::shared_ptr<Bvh> bvh;
  TriangleMesh mesh;  // in the mesh's own frame, for inside tests and vertex depths
  Aabb box;
};

Aabb meshBounds(const EnvironmentGeometry::MeshModel& mesh) {
  return mesh.box;
}

struct EnvironmentGeometry::Impl {
  struct Shell {
    int part = -1;
    std::vector<Eigen::Vector3d> vertices;
    std::vector<Eigen::Vector3i> triangles;
    std::shared_ptr<Bvh> bvh;
    Aabb box;
  };
  std::vector<std::string> part_names;
  std::vector<Shell> shells;
  std::shared_ptr<Bvh> all;                    // every triangle of every shell
  std::shared_ptr<TriangleAabbBvh> all_boxes;  // the same, for collision tests
  std::vector<int> triangle_part;              // part of each triangle of `all`
  std::vector<Eigen::Vector3d> all_vertices;
  std::vector<int> vertex_part;  // part of each vertex of `all`
  Aabb box;

  // Exact distance from p to the triangles of `bvh` (FCL, a sphere of radius 0 at p).
  static GeometryHit pointDistance(const std::shared_ptr<Bvh>& bvh, const Eigen::Vector3d& p) {
    const BvhDistance d = distanceToBvh(*bvh, {p, p, 0.0});
    return {std::max(0.0, d.distance), d.triangle};
  }

  GeometryHit segmentDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              double radius) const {
    if ((b - a).norm() < 1e-12) {
      GeometryHit hit = pointDistance(all, a);
      hit.distance -= radius;
      return hit;
    }
    const BvhDistance d = distanceToBvh(*all, {a, b, radius});
    return {d.distance, d.triangle};
  }

  bool capsuleCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) const {
    return collidesWithBvh(*all_boxes, {a, b, radius});
  }
};

EnvironmentGeometry::EnvironmentGeometry(const Scene& scene)
    : EnvironmentGeometry(scene.meshes(), [&] {
        std::vector<std::string> names;
        for (const EnvironmentMesh& m : scene.environment) names.push_back(m.name);
        return names;
      }()) {}

EnvironmentGeometry::EnvironmentGeometry(const std::vector<const TriangleMesh*>& meshes,
                                         std::vector<std::string> part_names)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.part_names = std::move(part_names);
  m.part_names.resize(meshes.size());
  std::vector<Eigen::Vector3i> all_triangles;
  for (size_t part = 0; part < meshes.size(); ++part) {
    const TriangleMesh& mesh = *meshes[part];
    for (const std::vector<int>& triangles : shellsOf(mesh)) {
      Impl::Shell shell;
      shell.part = static_cast<int>(part);
      std::vector<int> local(mesh.vertices.size(), -1);
      for (int t : triangles) {
        Eigen::Vector3i tri;
        for (int c = 0; c < 3; ++c) {
          int& l = local[mesh.triangles[t][c]];
          if (l < 0) {
            l = static_cast<int>(shell.vertices.size());
            shell.vertices.push_back(mesh.vertices[mesh.triangles[t][c]]);
            shell.box.extend(shell.vertices.back());
          }
          tri[c] = l;
        }
        shell.triangles.push_back(tri);
      }
      shell.bvh = makeBvh(shell.vertices, shell.triangles);
      const int base = static_cast<int>(m.all_vertices.size());
      for (const Eigen::Vector3d& v : shell.vertices) {
        m.all_vertices.push_back(v);
        m.vertex_part.push_back(shell.part);
        m.box.extend(v);
      }
      for (const Eigen::Vector3i& t : shell.triangles) {
        all_triangles.push_back(t + Eigen::Vector3i::Constant(base));
        m.triangle_part.push_back(shell.part);
      }
      m.shells.push_back(std::move(shell));
    }
  }
  m.all = makeBvh(m.all_vertices, all_triangles);
  m.all_boxes = makeBvh<TriangleAabbBvh>(m.all_vertices, all_triangles);
}

EnvironmentGeometry::EnvironmentGeometry(EnvironmentGeometry&&) noexcept = default;
EnvironmentGeometry& EnvironmentGeometry::operator=(EnvironmentGeometry&&) noexcept = default;
EnvironmentGeometry::~EnvironmentGeometry() = default;

const std::vector<std::string>& EnvironmentGeometry::partNames() const {
  return impl_->part_names;
}

std::string EnvironmentGeometry::partName(int part) const {
  return part >= 0 && part < static_cast<int>(impl_->part_names.size()) ? impl_->part_names[part]
                                                                        : "?";
}

int EnvironmentGeometry::shellCount() const {
  return static_cast<int>(impl_->shells.size());
}

bool EnvironmentGeometry::inside(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  if (!insideBox(m.box, p)) return false;
  for (const Impl::Shell& s : m.shells) {
    if (insideBox(s.box, p) && windingNumber(s.vertices, s.triangles, p) >= 0.5) return true;
  }
  return false;
}

GeometryHit EnvironmentGeometry::signedDistance(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  GeometryHit deepest{0, -1};
  bool is_inside = false;
  if (insideBox(m.box, p)) {
    for (const Impl::Shell& s : m.shells) {
      if (!insideBox(s.box, p) || windingNumber(s.vertices, s.triangles, p) < 0.5) continue;
      const double depth = Impl::pointDistance(s.bvh, p).distance;
      if (!is_inside || depth > deepest.distance) deepest = {depth, s.part};
      is_inside = true;
    }
  }
  if (is_inside) return {-deepest.distance, deepest.part};
  const GeometryHit hit = Impl::pointDistance(m.all, p);
  return {hit.distance, hit.part >= 0 ? m.triangle_part[hit.part] : -1};
}

bool EnvironmentGeometry::within(const Eigen::Vector3d& p, double threshold,
                                 bool surely_outside) const {
  if (!surely_outside && inside(p)) return true;
  return impl_->capsuleCollides(p, p, threshold);
}

// Tube depth where the centreline stays outside every shell (exact), else depth −∞ with the
// nearest part.
GeometryHit EnvironmentGeometry::outsideTubeDepth(const Eigen::Vector3d& a,
                                                  const Eigen::Vector3d& b, double radius) const {
  const Impl& m = *impl_;
  const GeometryHit centreline = m.segmentDistance(a, b, 0.0);
  const int part = centreline.part >= 0 ? m.triangle_part[centreline.part] : -1;
  if (centreline.distance > 0 && !inside(0.5 * (a + b)))
    return {radius - centreline.distance, part};
  return {-std::numeric_limits<double>::infinity(), part};
}

// The lowest signed distance of `samples` >= 2 points spread evenly from a to b.
GeometryHit EnvironmentGeometry::lowestAlong(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                             int samples, int part) const {
  GeometryHit lowest{std::numeric_limits<double>::infinity(), part};
  for (int i = 0; i < samples; ++i) {
    const GeometryHit hit = signedDistance(a + (b - a) * (double(i) / (samples - 1)));
    if (hit.distance < lowest.distance) lowest = hit;
  }
  return lowest;
}

// Tube depth from centreline samples every kTubeSampleSpacing (for a centreline in a shell).
GeometryHit EnvironmentGeometry::sampledTubeDepth(const Eigen::Vector3d& a,
                                                  const Eigen::Vector3d& b, double radius,
                                                  int part) const {
  const int n = std::max(2, static_cast<int>(std::ceil((b - a).norm() / kTubeSampleSpacing)) + 1);
  const GeometryHit lowest = lowestAlong(a, b, n, part);
  return {radius - lowest.distance, lowest.part};
}

GeometryHit EnvironmentGeometry::tubeDepth(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                           double radius) const {
  const GeometryHit outside = outsideTubeDepth(a, b, radius);
  if (std::isfinite(outside.distance)) return outside;
  return sampledTubeDepth(a, b, radius, outside.part);  // the centreline touches or enters a shell
}

bool EnvironmentGeometry::tubeWithin(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double radius, double allowed) const {
  const double shrunk = radius - allowed;
  if (shrunk > 1e-6 && !impl_->capsuleCollides(a, b, shrunk) && !inside(0.5 * (a + b))) {
    return true;  // the shrunk tube touches no surface and is not inside a shell
  }
  const GeometryHit outside = outsideTubeDepth(a, b, radius);
  if (std::isfinite(outside.distance)) return outside.distance <= allowed;
  // Within means the centreline's signed distance stays >= shrunk. It is 1-Lipschitz, so samples
  // every s bound it from below by their lowest − s/2, and then tubeDepth's finer samples, which
  // cannot read lower than the centreline's true minimum, clear too.
  const double length = (b - a).norm();
  const int coarse = std::max(2, static_cast<int>(std::ceil(length / kTubeCertifySpacing)) + 1);
  const double spacing = length / (coarse - 1);
  if (lowestAlong(a, b, coarse, -1).distance - 0.5 * spacing >= shrunk) return true;
  return sampledTubeDepth(a, b, radius, outside.part).distance <= allowed;
}

std::shared_ptr<const EnvironmentGeometry::MeshModel> EnvironmentGeometry::prepare(
    const TriangleMesh& mesh_M) const {
  auto model = std::make_shared<MeshModel>();
  model->mesh = mesh_M;
  model->bvh = makeBvh(mesh_M.vertices, mesh_M.triangles);
  model->box = bounds(mesh_M);
  return model;
}

GeometryHit EnvironmentGeometry::meshDistance(const MeshModel& mesh, const Eigen::Isometry3d& X_WM,
                                              double stop_beyond) const {
  const Impl& m = *impl_;
  // Bounding boxes first: most links are far from everything.
  Aabb box_W;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? mesh.box.max.x() : mesh.box.min.x(),
                                 (k & 2) ? mesh.box.max.y() : mesh.box.min.y(),
                                 (k & 4) ? mesh.box.max.z() : mesh.box.min.z());
    box_W.extend(X_WM * corner);
  }
  const double box_gap = boxDistance(box_W, m.box);
  if (box_gap > stop_beyond) return {box_gap, -1};

  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = X_WM.linear();
  X.translation() = X_WM.translation();
  fcl::DistanceRequestd request;
  // FCL keeps the smallest triangle-pair distance found so far and prunes every pair of bounding
  // volumes at least that far apart. Starting it at stop_beyond prunes everything farther than
  // stop_beyond from the start: the result is min(the exact distance, stop_beyond), and below
  // stop_beyond it is the same minimum over the same triangle pairs as an unseeded query. (At 0
  // FCL would stop at once, taking the seed for a contact, so a zero stop_beyond is not seeded.)
  fcl::DistanceResultd result(stop_beyond > 0 ? stop_beyond : std::numeric_limits<double>::max());
  fcl::distance(mesh.bvh.get(), X, m.all.get(), fcl::Transform3d::Identity(), request, result);
  const int part = result.b2 >= 0 ? m.triangle_part[result.b2] : -1;
  if (result.min_distance > 0) return {result.min_distance, part};

  // Touching or overlapping: the deepest vertex of either mesh inside the other.
  GeometryHit deepest{0, part};
  for (const Eigen::Vector3d& v_M : mesh.mesh.vertices) {
    // Only a vertex inside a shell can be deeper than 0: signedDistance of any other is ≥ 0, and
    // its FCL point distance would be spent for nothing.
    const Eigen::Vector3d p_W = X_WM * v_M;
    if (!inside(p_W)) continue;
    const GeometryHit hit = signedDistance(p_W);
    if (hit.distance < deepest.distance) deepest = hit;
  }
  const Eigen::Isometry3d X_MW = X_WM.inverse();
  for (size_t v = 0; v < m.all_vertices.size(); ++v) {
    const Eigen::Vector3d p_M = X_MW * m.all_vertices[v];
    if (!insideBox(mesh.box, p_M)) continue;
    if (windingNumber(mesh.mesh.vertices, mesh.mesh.triangles, p_M) < 0.5) continue;
    const double depth = Impl::pointDistance(mesh.bvh, p_M).distance;
    if (-depth < deepest.distance) {
      deepest = {-depth, m.vertex_part[v]};
    }
  }
  return deepest;
}

}  // namespace augment
