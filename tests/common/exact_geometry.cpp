#include "common/exact_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "augment/scene.h"

namespace testing_common {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Squared distance from p to the box [lo, hi] (0 inside).
double boxDistance2(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& hi) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
    d2 += e * e;
  }
  return d2;
}

bool inBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

Eigen::Vector3d closestPointOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0) return a;
  return a + std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) * ab;
}

// Union-find over vertex ids.
int findRoot(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

}  // namespace

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5: find the Voronoi region of p.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) {
    // Degenerate (collinear) triangle that fell through every edge region: nearest of its edges.
    const std::array<Eigen::Vector3d, 3> q = {closestPointOnSegment(p, a, b),
                                              closestPointOnSegment(p, b, c),
                                              closestPointOnSegment(p, c, a)};
    return *std::min_element(q.begin(), q.end(), [&](const auto& x, const auto& y) {
      return (x - p).squaredNorm() < (y - p).squaredNorm();
    });
  }
  const double v = vb / sum, w = vc / sum;
  return a + v * ab + w * ac;
}

double solidAngle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  const Eigen::Vector3d& c) {
  // Van Oosterom & Strackee (1983): tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (a·c)|b| +
  // (b·c)|a|), with a, b, c relative to p.
  const Eigen::Vector3d x = a - p, y = b - p, z = c - p;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  const double numerator = x.dot(y.cross(z));
  const double denominator = lx * ly * lz + x.dot(y) * lz + x.dot(z) * ly + y.dot(z) * lx;
  return 2 * std::atan2(numerator, denominator);
}

ExactEnvironment ExactEnvironment::fromScene(const augment::Scene& scene) {
  ExactEnvironment env;
  for (const augment::EnvironmentMesh& m : scene.environment) env.addPart(m.name, m.mesh);
  return env;
}

int ExactEnvironment::addPart(const std::string& name, const augment::TriangleMesh& mesh_W) {
  const int part = static_cast<int>(part_names_.size());
  part_names_.push_back(name);

  // Vertex ids by exact position, so coincident vertices with different indices are one vertex.
  std::map<std::array<double, 3>, int> id_of;
  std::vector<int> id(mesh_W.vertices.size());
  for (size_t v = 0; v < mesh_W.vertices.size(); ++v) {
    const Eigen::Vector3d& x = mesh_W.vertices[v];
    id[v] = id_of.try_emplace({x.x(), x.y(), x.z()}, static_cast<int>(id_of.size())).first->second;
  }
  std::vector<int> parent(id_of.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const Eigen::Vector3i& t : mesh_W.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= static_cast<int>(mesh_W.vertices.size())) {
        throw std::invalid_argument("ExactEnvironment: part '" + name +
                                    "' has a triangle index out of range");
      }
    }
    parent[findRoot(parent, id[t[1]])] = findRoot(parent, id[t[0]]);
    parent[findRoot(parent, id[t[2]])] = findRoot(parent, id[t[0]]);
  }

  // One shell per root, in order of first appearance; directed edge counts for closedness.
  std::map<int, int> shell_of_root;
  std::vector<std::map<std::pair<int, int>, int>> directed;
  const size_t first = shells_.size();
  for (const Eigen::Vector3i& t : mesh_W.triangles) {
    const int root = findRoot(parent, id[t[0]]);
    const auto [it, added] =
        shell_of_root.try_emplace(root, static_cast<int>(shells_.size() - first));
    if (added) {
      Shell s;
      s.part = part;
      s.lo = Eigen::Vector3d::Constant(kInf);
      s.hi = Eigen::Vector3d::Constant(-kInf);
      shells_.push_back(std::move(s));
      directed.emplace_back();
    }
    Shell& s = shells_[first + it->second];
    Triangle tri{mesh_W.vertices[t[0]], mesh_W.vertices[t[1]], mesh_W.vertices[t[2]], {}, {}};
    tri.lo = tri.a.cwiseMin(tri.b).cwiseMin(tri.c);
    tri.hi = tri.a.cwiseMax(tri.b).cwiseMax(tri.c);
    s.lo = s.lo.cwiseMin(tri.lo);
    s.hi = s.hi.cwiseMax(tri.hi);
    s.triangles.push_back(tri);
    for (int k = 0; k < 3; ++k) ++directed[it->second][{id[t[k]], id[t[(k + 1) % 3]]}];
  }
  // Closed: every directed edge used once, and its reverse used once.
  for (size_t k = 0; k < directed.size(); ++k) {
    bool closed = true;
    for (const auto& [edge, count] : directed[k]) {
      const auto reverse = directed[k].find({edge.second, edge.first});
      if (count != 1 || reverse == directed[k].end() || reverse->second != 1) {
        closed = false;
        break;
      }
    }
    shells_[first + k].closed = closed;
  }
  return part;
}

int ExactEnvironment::triangleCount() const {
  int n = 0;
  for (const Shell& s : shells_) n += static_cast<int>(s.triangles.size());
  return n;
}

double ExactEnvironment::shellDistance2(const Shell& shell, const Eigen::Vector3d& p_W,
                                        double best2) const {
  for (const Triangle& t : shell.triangles) {
    if (boxDistance2(p_W, t.lo, t.hi) >= best2) continue;
    best2 = std::min(best2, (closestPointOnTriangle(p_W, t.a, t.b, t.c) - p_W).squaredNorm());
  }
  return best2;
}

double ExactEnvironment::windingNumber(const Eigen::Vector3d& p_W, int shell) const {
  double sum = 0;
  for (const Triangle& t : shells_.at(shell).triangles) sum += solidAngle(p_W, t.a, t.b, t.c);
  return sum / (4 * std::numbers::pi);
}

bool ExactEnvironment::insideShell(const Shell& shell, const Eigen::Vector3d& p_W) const {
  if (shell.closed && !inBox(p_W, shell.lo, shell.hi)) return false;
  double sum = 0;
  for (const Triangle& t : shell.triangles) sum += solidAngle(p_W, t.a, t.b, t.c);
  return sum >= 2 * std::numbers::pi;  // w >= 0.5
}

double ExactEnvironment::unsignedDistance(const Eigen::Vector3d& p_W, int* part) const {
  // Shells nearest box first, so the pruning bound tightens early.
  std::vector<std::pair<double, int>> order;
  order.reserve(shells_.size());
  for (size_t s = 0; s < shells_.size(); ++s) {
    order.emplace_back(boxDistance2(p_W, shells_[s].lo, shells_[s].hi), static_cast<int>(s));
  }
  std::sort(order.begin(), order.end());
  double best2 = kInf;
  int best_part = -1;
  for (const auto& [box2, s] : order) {
    if (box2 >= best2) break;
    const double d2 = shellDistance2(shells_[s], p_W, best2);
    if (d2 < best2) {
      best2 = d2;
      best_part = shells_[s].part;
    }
  }
  if (part) *part = best_part;
  return std::sqrt(best2);
}

bool ExactEnvironment::inside(const Eigen::Vector3d& p_W) const {
  for (const Shell& s : shells_) {
    if (insideShell(s, p_W)) return true;
  }
  return false;
}

double ExactEnvironment::depth(const Eigen::Vector3d& p_W, int* part) const {
  double deepest = -1;
  int deepest_part = -1;
  for (const Shell& s : shells_) {
    if (!insideShell(s, p_W)) continue;
    const double d = std::sqrt(shellDistance2(s, p_W, kInf));
    if (d > deepest) {
      deepest = d;
      deepest_part = s.part;
    }
  }
  if (part) *part = deepest_part;
  return std::max(deepest, 0.0);
}

double ExactEnvironment::signedDistance(const Eigen::Vector3d& p_W, int* part) const {
  int inside_part = -1;
  const double d = depth(p_W, &inside_part);
  if (inside_part >= 0) {
    if (part) *part = inside_part;
    return -d;
  }
  return unsignedDistance(p_W, part);
}

double ExactEnvironment::tubeDepth(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                                   double radius, double spacing, int* part) const {
  if (!(spacing > 0)) throw std::invalid_argument("tubeDepth: spacing must be positive");
  const double length = (b_W - a_W).norm();
  const long n = std::max(1L, static_cast<long>(std::ceil(length / spacing)));
  const double step = length / static_cast<double>(n);
  double least = kInf;
  int least_part = -1;
  for (long k = 0; k <= n;) {
    const Eigen::Vector3d x_W =
        a_W + (static_cast<double>(k) / static_cast<double>(n)) * (b_W - a_W);
    int p = -1;
    const double d = signedDistance(x_W, &p);
    if (d < least) {
      least = d;
      least_part = p;
    }
    // Samples k + j with j·step <= d − least have signed distance >= least (1-Lipschitz): skip
    // them. The margin keeps rounding in d from skipping a sample that ties with `least`.
    long skip = 0;
    if (step > 0 && std::isfinite(d)) {
      const double slack = d - least - 1e-12 * (1 + std::abs(d));
      skip = static_cast<long>(std::clamp(slack / step, 0.0, static_cast<double>(n)));
    }
    k += 1 + skip;
  }
  if (part) *part = least_part;
  return radius - least;
}

}  // namespace testing_common
