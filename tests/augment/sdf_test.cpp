// Signed distance field: accuracy against exact distances (analytic for a box, a union of
// overlapping boxes and a sphere; brute force over the triangles for the engine bay), the gradient
// of the interpolant, the behaviour outside the grid, and the on-disk cache.
#include "augment/sdf.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <numeric>
#include <random>

#include "common/run_command.h"
#include "common/scoped_env.h"
#include "core/input_error.h"

namespace {

namespace fs = std::filesystem;
using augment::SdfSettings;
using augment::SignedDistanceField;
using augment::TriangleMesh;
using Eigen::Vector3d;

const double kHalfDiagonal = std::sqrt(3.0) / 2;

using testing_common::sourceDir;

TriangleMesh box(const Vector3d& lo, const Vector3d& hi) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) {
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

// UV sphere, outward winding.
TriangleMesh sphere(const Vector3d& c, double r, int slices, int stacks) {
  TriangleMesh m;
  m.vertices.push_back(c + Vector3d(0, 0, -r));
  for (int s = 1; s < stacks; ++s) {
    const double theta = M_PI * s / stacks - M_PI / 2;
    for (int k = 0; k < slices; ++k) {
      const double phi = 2 * M_PI * k / slices;
      m.vertices.push_back(c + r * Vector3d(std::cos(theta) * std::cos(phi),
                                            std::cos(theta) * std::sin(phi), std::sin(theta)));
    }
  }
  m.vertices.push_back(c + Vector3d(0, 0, r));
  const int top = static_cast<int>(m.vertices.size()) - 1;
  const auto ring = [&](int s, int k) { return 1 + (s - 1) * slices + (k % slices); };
  for (int k = 0; k < slices; ++k) {
    m.triangles.emplace_back(0, ring(1, k + 1), ring(1, k));
    m.triangles.emplace_back(top, ring(stacks - 1, k), ring(stacks - 1, k + 1));
    for (int s = 1; s < stacks - 1; ++s) {
      m.triangles.emplace_back(ring(s, k), ring(s, k + 1), ring(s + 1, k + 1));
      m.triangles.emplace_back(ring(s, k), ring(s + 1, k + 1), ring(s + 1, k));
    }
  }
  return m;
}

double boxSdf(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  const Vector3d c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const Vector3d q = (p - c).cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Reference closest point on a triangle, computed differently from the library (projection onto
// the plane, else the nearest of the three edges).
Vector3d closestOnSegment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}
Vector3d closestOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                           const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a);
  if (n.squaredNorm() > 0) {
    const Vector3d q = p - (p - a).dot(n) / n.squaredNorm() * n;
    if ((b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
        (a - c).cross(q - c).dot(n) >= 0) {
      return q;
    }
  }
  Vector3d best = closestOnSegment(p, a, b);
  for (const Vector3d& q : {closestOnSegment(p, b, c), closestOnSegment(p, c, a)}) {
    if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
  }
  return best;
}

// Solid angle of triangle (a, b, c) seen from p over 4 pi (Van Oosterom & Strackee).
double windingContribution(const Vector3d& p, const Vector3d& A, const Vector3d& B,
                           const Vector3d& C) {
  const Vector3d a = A - p, b = B - p, c = C - p;
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double det = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return std::atan2(det, den) / (2 * M_PI);
}

// Exact reference for the union of closed shells: triangles tagged by shell.
struct Reference {
  std::vector<std::array<Vector3d, 3>> tris;
  std::vector<int> shell;

  void add(const TriangleMesh& m) {
    // Shells = connected components of the mesh (by vertex index).
    std::vector<int> parent(m.vertices.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](int v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (const Eigen::Vector3i& t : m.triangles) {
      parent[find(t[1])] = find(t[0]);
      parent[find(t[2])] = find(t[0]);
    }
    const int base = shell.empty() ? 0 : *std::max_element(shell.begin(), shell.end()) + 1;
    for (const Eigen::Vector3i& t : m.triangles) {
      tris.push_back({m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]});
      shell.push_back(base + find(t[0]));
    }
  }
  // Generalized winding number, skipping one shell (-1: none).
  double winding(const Vector3d& p, int skip_shell = -1) const {
    double w = 0;
    for (size_t t = 0; t < tris.size(); ++t) {
      if (shell[t] != skip_shell) w += windingContribution(p, tris[t][0], tris[t][1], tris[t][2]);
    }
    return w;
  }
  // Signed distance to the union; false when p is inside and its nearest triangle point lies
  // inside (or on) another shell, where the exact union depth is not known by this brute force.
  bool signedDistance(const Vector3d& p, double* d) const {
    double best = std::numeric_limits<double>::infinity();
    size_t best_t = 0;
    Vector3d best_q = Vector3d::Zero();
    for (size_t t = 0; t < tris.size(); ++t) {
      const Vector3d q = closestOnTriangle(p, tris[t][0], tris[t][1], tris[t][2]);
      const double d2 = (q - p).squaredNorm();
      if (d2 < best) best = d2, best_t = t, best_q = q;
    }
    const bool inside = winding(p) > 0.5;
    *d = inside ? -std::sqrt(best) : std::sqrt(best);
    return !inside || winding(best_q, shell[best_t]) < 0.25;
  }
};

std::vector<TriangleMesh> bayMeshes() {
  std::vector<TriangleMesh> out;
  for (const char* part : {"platform", "front", "engine", "tank", "pulley", "alternator", "hood"}) {
    out.push_back(
        augment::loadMesh(sourceDir() / "assets" / "meshes" / (std::string(part) + ".obj")));
  }
  return out;
}

std::vector<const TriangleMesh*> pointers(const std::vector<TriangleMesh>& meshes) {
  std::vector<const TriangleMesh*> out;
  for (const TriangleMesh& m : meshes) out.push_back(&m);
  return out;
}

// Voxel-centre box of a field, where interpolation applies.
Vector3d centreMax(const SignedDistanceField& sdf) {
  return sdf.origin + sdf.resolution * (sdf.dims - Eigen::Vector3i::Ones()).cast<double>();
}

Vector3d uniformIn(std::mt19937_64& rng, const Vector3d& lo, const Vector3d& hi) {
  std::uniform_real_distribution<double> u(0, 1);
  return lo + Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
}

TEST(Sdf, GridLayoutFollowsTheSettings) {
  const TriangleMesh cube = box({-0.2, -0.2, -0.2}, {0.2, 0.2, 0.2});
  SdfSettings s;
  s.resolution = 0.05;
  s.min = Vector3d(-1, -0.5, -0.25);
  s.max = Vector3d(1, 0.5, 0.25);
  const SignedDistanceField sdf = augment::buildSdf({&cube}, s);
  EXPECT_EQ(sdf.dims, Eigen::Vector3i(40, 20, 10));
  EXPECT_NEAR((sdf.origin - Vector3d(-0.975, -0.475, -0.225)).norm(), 0, 1e-12);
  EXPECT_EQ(sdf.values.size(), 40u * 20 * 10);
}

TEST(Sdf, BoxMatchesAnalyticDistance) {
  const Vector3d lo(-0.31, -0.22, -0.4), hi(0.27, 0.35, 0.12);
  const TriangleMesh cube = box(lo, hi);
  SdfSettings s;
  s.resolution = 0.02;
  s.min = Vector3d::Constant(-0.7);
  s.max = Vector3d::Constant(0.7);
  const SignedDistanceField sdf = augment::buildSdf({&cube}, s);
  const double h = s.resolution;
  // Voxel centres: exact in the narrow band, within h/2 beyond it.
  double worst_band = 0, worst_far = 0;
  for (int k = 0; k < sdf.dims.z(); ++k) {
    for (int j = 0; j < sdf.dims.y(); ++j) {
      for (int i = 0; i < sdf.dims.x(); ++i) {
        const double ref = boxSdf(sdf.centre(i, j, k), lo, hi);
        const double err = std::abs(sdf.at(i, j, k) - ref);
        double& worst = std::abs(ref) < 2 * h ? worst_band : worst_far;
        worst = std::max(worst, err);
      }
    }
  }
  EXPECT_LT(worst_band, 1e-6);  // float storage of exact distances
  EXPECT_LE(worst_far, 0.5 * h + 1e-6);
  // Random points: interpolation stays within sqrt(3)/2 h.
  std::mt19937_64 rng(7);
  for (int n = 0; n < 20000; ++n) {
    const Vector3d p = uniformIn(rng, sdf.origin, centreMax(sdf));
    ASSERT_NEAR(sdf.value(p), boxSdf(p, lo, hi), kHalfDiagonal * h) << p.transpose();
  }
}

// The sampler's fast path (points strictly inside the centre box) must give the general path's
// bits, value and gradient, so that taking it changed no result of the solver.
TEST(Sdf, FastPathGivesTheGeneralPathsBits) {
  const TriangleMesh cube = box({-0.31, -0.22, -0.4}, {0.27, 0.35, 0.12});
  SdfSettings s;
  s.resolution = 0.02;
  s.min = Vector3d::Constant(-0.7);
  s.max = Vector3d::Constant(0.7);
  const SignedDistanceField sdf = augment::buildSdf({&cube}, s);
  const augment::SdfSampler sampler(sdf);
  std::mt19937_64 rng(11);
  int inside = 0;
  for (int n = 0; n < 50000; ++n) {
    // Mostly inside, some on and beyond the box's faces (the general path).
    const Vector3d p = uniformIn(rng, sdf.origin - Vector3d::Constant(0.05),
                                 centreMax(sdf) + Vector3d::Constant(0.05));
    Vector3d g_fast, g_general;
    int cell_fast[3], cell_general[3];
    const double fast = sampler.value(p, &g_fast, cell_fast);
    const double general = sampler.valueClamped(p, &g_general, cell_general);
    const Vector3d u = (p - sdf.origin) / sdf.resolution;
    inside += (u.array() > 0).all() && (u.array() < (sdf.dims.cast<double>().array() - 1)).all();
    ASSERT_EQ(std::memcmp(&fast, &general, sizeof fast), 0) << p.transpose();
    ASSERT_EQ(g_fast, g_general) << p.transpose();
    ASSERT_TRUE(std::equal(cell_fast, cell_fast + 3, cell_general)) << p.transpose();
  }
  EXPECT_GT(inside, 40000);
  EXPECT_LT(inside, 50000);
}

TEST(Sdf, OverlappingShellsGiveTheUnionsDepth) {
  // Two boxes overlapping on x in [-0.1, 0.1]; their union is the box [-0.5, 0.5] x [-0.3, 0.3]^2.
  // The buried faces at x = +-0.1 must not make the centre look shallow.
  TriangleMesh both = box({-0.5, -0.3, -0.3}, {0.1, 0.3, 0.3});
  const TriangleMesh b = box({-0.1, -0.3001, -0.2999}, {0.5, 0.3001, 0.2999});
  for (const Eigen::Vector3i& t : b.triangles)
    both.triangles.push_back(t + Eigen::Vector3i::Constant(8));
  both.vertices.insert(both.vertices.end(), b.vertices.begin(), b.vertices.end());
  ASSERT_TRUE(augment::checkWatertight(both).watertight());
  SdfSettings s;
  s.resolution = 0.02;
  s.min = Vector3d::Constant(-0.8);
  s.max = Vector3d::Constant(0.8);
  const SignedDistanceField sdf = augment::buildSdf({&both}, s);
  const Vector3d lo(-0.5, -0.3, -0.3), hi(0.5, 0.3, 0.3);
  EXPECT_NEAR(sdf.value(Vector3d(0, 0, 0)), -0.3, kHalfDiagonal * s.resolution);
  EXPECT_NEAR(sdf.value(Vector3d(0.1, 0.05, 0)), -0.25, kHalfDiagonal * s.resolution);
  std::mt19937_64 rng(11);
  double worst = 0;
  Vector3d worst_p = Vector3d::Zero();
  for (int n = 0; n < 20000; ++n) {
    const Vector3d p = uniformIn(rng, sdf.origin, centreMax(sdf));
    // The second box is 0.1 mm taller/narrower; the analytic reference ignores that.
    const double err = std::abs(sdf.value(p) - boxSdf(p, lo, hi));
    if (err > worst) worst = err, worst_p = p;
  }
  EXPECT_LE(worst, kHalfDiagonal * s.resolution + 2e-4)
      << "at " << worst_p.transpose() << ": " << sdf.value(worst_p) << " vs "
      << boxSdf(worst_p, lo, hi);
}

TEST(Sdf, SphereMatchesAnalyticDistance) {
  const double r = 0.4;
  const TriangleMesh ball = sphere(Vector3d(0.01, -0.02, 0.03), r, 64, 32);
  ASSERT_TRUE(augment::checkWatertight(ball).watertight());
  SdfSettings s;
  s.resolution = 0.025;
  s.min = Vector3d::Constant(-0.6);
  s.max = Vector3d::Constant(0.6);
  const SignedDistanceField sdf = augment::buildSdf({&ball}, s);
  // The polyhedron lies within r (1 - cos(pi / 32)) = 1.9 mm of the sphere.
  const double chord = r * (1 - std::cos(M_PI / 32));
  std::mt19937_64 rng(3);
  for (int n = 0; n < 20000; ++n) {
    const Vector3d p = uniformIn(rng, sdf.origin, centreMax(sdf));
    const double ref = (p - Vector3d(0.01, -0.02, 0.03)).norm() - r;
    ASSERT_NEAR(sdf.value(p), ref, kHalfDiagonal * s.resolution + chord) << p.transpose();
  }
}

class EngineBaySdf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    meshes_ = new std::vector<TriangleMesh>(bayMeshes());
    sdf_ = new SignedDistanceField(augment::buildSdf(pointers(*meshes_), SdfSettings{}, &stats_));
  }
  static void TearDownTestSuite() {
    delete sdf_;
    delete meshes_;
  }
  static std::vector<TriangleMesh>* meshes_;
  static SignedDistanceField* sdf_;
  static augment::SdfBuildStats stats_;
};
std::vector<TriangleMesh>* EngineBaySdf::meshes_ = nullptr;
SignedDistanceField* EngineBaySdf::sdf_ = nullptr;
augment::SdfBuildStats EngineBaySdf::stats_;

TEST_F(EngineBaySdf, MatchesBruteForceDistanceAtRandomPoints) {
  const SignedDistanceField& sdf = *sdf_;
  const double h = sdf.resolution;
  EXPECT_EQ(stats_.open_meshes, 0);
  Reference ref;
  for (const TriangleMesh& m : *meshes_) ref.add(m);
  std::mt19937_64 rng(2024);
  // Uniform over the grid, plus points within 3 cm of random surface points.
  std::vector<Vector3d> points;
  for (int n = 0; n < 3000; ++n) points.push_back(uniformIn(rng, sdf.origin, centreMax(sdf)));
  std::uniform_int_distribution<size_t> pick(0, ref.tris.size() - 1);
  std::uniform_real_distribution<double> u(0, 1);
  while (points.size() < 6000) {
    const auto& t = ref.tris[pick(rng)];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vector3d s = t[0] + a * (t[1] - t[0]) + b * (t[2] - t[0]);
    const Vector3d p = s + uniformIn(rng, Vector3d::Constant(-0.03), Vector3d::Constant(0.03));
    if ((p.array() >= sdf.origin.array()).all() && (p.array() <= centreMax(sdf).array()).all()) {
      points.push_back(p);
    }
  }
  int checked = 0, inside = 0, wrong_sign = 0;
  double worst = 0;
  Vector3d worst_p = Vector3d::Zero();
  for (const Vector3d& p : points) {
    double d;
    if (!ref.signedDistance(p, &d)) continue;  // depth under a buried face: not known exactly
    ++checked;
    inside += d < 0;
    const double v = sdf.value(p);
    if (std::abs(v - d) > worst) worst = std::abs(v - d), worst_p = p;
    if (std::abs(d) > h && (v < 0) != (d < 0)) ++wrong_sign;
  }
  std::printf("checked %d points (%d inside), worst error %.4f m at (%.3f %.3f %.3f)\n", checked,
              inside, worst, worst_p.x(), worst_p.y(), worst_p.z());
  EXPECT_GT(checked, 5000);
  EXPECT_GT(inside, 300);
  EXPECT_LE(worst, kHalfDiagonal * h);
  EXPECT_EQ(wrong_sign, 0);
}

TEST_F(EngineBaySdf, TunnelUnderTheEngineIsFree) {
  // The body's centre column: 6 cm of free space between the platform and the body's bottom.
  // (Trilinear interpolation flattens the ridge between the two surfaces: 2.5 cm at the centres
  // 0.5 cm above and below.)
  const Vector3d centre(0, 0.75, 0.03);
  EXPECT_NEAR(sdf_->value(centre), 0.03, kHalfDiagonal * sdf_->resolution);
  // A 1 cm rope passes along the engine's x axis (yaw 0.2) through the tunnel.
  for (double s = -0.3; s <= 0.3; s += 0.01) {
    const Vector3d p(s * std::cos(0.2), 0.75 + s * std::sin(0.2), 0.03);
    EXPECT_GT(sdf_->value(p), 0.015) << "s = " << s;
  }
  EXPECT_LT(sdf_->value(Vector3d(0, 0.75, 0.2)), -0.1);  // inside the block
}

TEST_F(EngineBaySdf, GradientIsTheInterpolantsGradient) {
  const SignedDistanceField& sdf = *sdf_;
  std::mt19937_64 rng(5);
  const double eps = 1e-6;
  int tested = 0;
  double worst = 0;
  const Vector3d margin = Vector3d::Constant(0.3);
  for (int n = 0; n < 5000; ++n) {
    const Vector3d p = uniformIn(rng, sdf.origin - margin, centreMax(sdf) + margin);
    // The interpolant is only piecewise smooth: skip points near a cell face (and so near the
    // centre box's faces, where |p - q| also curves sharply): within 0.05 voxels, 0.5 mm.
    const Vector3d u = (p - sdf.origin) / sdf.resolution;
    bool near_face = false;
    for (int a = 0; a < 3; ++a) near_face |= std::abs(u[a] - std::round(u[a])) < 0.05;
    if (near_face) continue;
    Vector3d g;
    const double v = sdf.value(p, &g);
    EXPECT_EQ(v, sdf.value(p));
    Vector3d numeric;
    for (int a = 0; a < 3; ++a) {
      Vector3d dp = Vector3d::Zero();
      dp[a] = eps;
      numeric[a] = (sdf.value(p + dp) - sdf.value(p - dp)) / (2 * eps);
    }
    // Central differences of a trilinear cell are exact up to rounding of values ~1 (about
    // 1e-16 / 1e-6 = 1e-10); outside the box |p - q| adds eps^2 / |p - q|^2 < 1e-5 here.
    worst = std::max(worst, (numeric - g).norm());
    ++tested;
  }
  EXPECT_GT(tested, 3000);
  EXPECT_LT(worst, 1e-5);
}

TEST_F(EngineBaySdf, OutsideTheGridAddsTheDistanceToTheGrid) {
  const SignedDistanceField& sdf = *sdf_;
  const Vector3d hi = centreMax(sdf);
  // Above the grid over the engine: value at the top face plus the height above it.
  const Vector3d q(0.02, 0.75, hi.z());
  Vector3d gq, gp;
  const double vq = sdf.value(q, &gq);
  const double vp = sdf.value(q + Vector3d(0, 0, 0.5), &gp);
  EXPECT_NEAR(vp, vq + 0.5, 1e-12);
  EXPECT_NEAR(gp.z(), 1.0, 1e-12);  // the z component of the interpolant is dropped
  EXPECT_NEAR(gp.x(), gq.x(), 1e-12);
  EXPECT_NEAR(gp.y(), gq.y(), 1e-12);
  // Beyond a corner: the distance to the corner adds up.
  const Vector3d corner = sdf.origin;
  const Vector3d far = corner - Vector3d(0.3, 0.4, 0.0);
  Vector3d gf;
  EXPECT_NEAR(sdf.value(far, &gf), sdf.at(0, 0, 0) + 0.5, 1e-6);
  EXPECT_NEAR(gf.x(), -0.6, 1e-12);  // x, y: the unit vector from the corner
  EXPECT_NEAR(gf.y(), -0.8, 1e-12);  // (z is the interpolant's own slope there)
  // Continuity across the face.
  EXPECT_NEAR(sdf.value(q + Vector3d(0, 0, 1e-9)), vq, 1e-8);
  // Far away reads as free space.
  EXPECT_GT(sdf.value(Vector3d(5, 5, 5)), 4.0);
  EXPECT_TRUE(std::isnan(sdf.value(Vector3d(NAN, 0.5, 0.2))));
}

// lipschitzRadius (the occupancy memo's skip radius) bounds the change of the interpolant, inside
// and outside the grid, including near the engine's surfaces where the local bound is used.
TEST_F(EngineBaySdf, LipschitzRadiusBoundsTheChange) {
  const SignedDistanceField& sdf = *sdf_;
  ASSERT_GT(sdf.lipschitz.global, 1.0);
  ASSERT_FALSE(sdf.lipschitz.inv_dilated.empty());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  int local_wider = 0;
  double worst = 0;  // largest |ΔSDF| / reach seen
  for (int t = 0; t < 20000; ++t) {
    const Vector3d p(-0.7 + 1.4 * u(rng), -0.1 + 2.1 * u(rng), -0.2 + 1.1 * u(rng));
    const double reach = 0.2 * u(rng) + 1e-4;
    const double r = augment::lipschitzRadius(augment::SdfSampler(sdf), sdf.lipschitz, p, reach);
    ASSERT_GT(r, 0);
    local_wider += r > reach / sdf.lipschitz.global;
    const Vector3d dir = Vector3d(n(rng), n(rng), n(rng)).normalized();
    for (const double f : {0.25, 0.5, 0.75, 0.999}) {
      const double change = std::abs(sdf.value(p + f * r * dir) - sdf.value(p));
      worst = std::max(worst, change / reach);
    }
  }
  EXPECT_LT(worst, 1.0);
  EXPECT_GT(local_wider, 1000) << "the local bound should often beat the global one";
}

TEST(Sdf, OpenMeshStillGetsASign) {
  // A box with one triangle missing: sign by majority vote of three ray directions.
  TriangleMesh open = box({-0.2, -0.2, -0.2}, {0.2, 0.2, 0.2});
  open.triangles.erase(open.triangles.begin() + 1);  // one triangle of the bottom face
  SdfSettings s;
  s.resolution = 0.02;
  s.min = Vector3d::Constant(-0.5);
  s.max = Vector3d::Constant(0.5);
  augment::SdfBuildStats stats;
  const SignedDistanceField sdf = augment::buildSdf({&open}, s, &stats);
  EXPECT_EQ(stats.open_meshes, 1);
  EXPECT_NEAR(sdf.value(Vector3d(0, 0, 0)), -0.2, 0.02);
  EXPECT_NEAR(sdf.value(Vector3d(0.05, -0.05, 0.1)), -0.1, 0.02);
  EXPECT_NEAR(sdf.value(Vector3d(0.35, 0, 0)), 0.15, 0.02);
  int wrong = 0;
  for (int k = 0; k < sdf.dims.z(); ++k) {
    for (int j = 0; j < sdf.dims.y(); ++j) {
      for (int i = 0; i < sdf.dims.x(); ++i) {
        const double ref =
            boxSdf(sdf.centre(i, j, k), Vector3d::Constant(-0.2), Vector3d::Constant(0.2));
        wrong += std::abs(ref) > s.resolution && (sdf.at(i, j, k) < 0) != (ref < 0);
      }
    }
  }
  EXPECT_EQ(wrong, 0);
}

TEST(Sdf, BadSettingsAreInputErrors) {
  const TriangleMesh cube = box({0, 0, 0}, {1, 1, 1});
  SdfSettings s;
  s.resolution = 0;
  EXPECT_THROW(augment::buildSdf({&cube}, s), core::InputError);
  s = SdfSettings{};
  s.max.x() = s.min.x() + 0.5 * s.resolution;
  EXPECT_THROW(augment::buildSdf({&cube}, s), core::InputError);
}

TEST(Sdf, PointTriangleDistance) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_DOUBLE_EQ(augment::pointTriangleDistanceSquared({0.2, 0.2, 0.5}, a, b, c), 0.25);
  EXPECT_DOUBLE_EQ(augment::pointTriangleDistanceSquared({-1, -1, 0}, a, b, c), 2.0);
  EXPECT_DOUBLE_EQ(augment::pointTriangleDistanceSquared({1, 1, 0}, a, b, c), 0.5);
  EXPECT_DOUBLE_EQ(augment::pointTriangleDistanceSquared({0.5, -2, 0}, a, b, c), 4.0);
  // Degenerate (collinear) triangle: distance to the segment.
  EXPECT_DOUBLE_EQ(augment::pointTriangleDistanceSquared({0.5, 1, 0}, a, b, 0.5 * (a + b)), 1.0);
  std::mt19937_64 rng(1);
  for (int n = 0; n < 2000; ++n) {
    const Vector3d A = uniformIn(rng, Vector3d::Constant(-1), Vector3d::Constant(1));
    const Vector3d B = uniformIn(rng, Vector3d::Constant(-1), Vector3d::Constant(1));
    const Vector3d C = uniformIn(rng, Vector3d::Constant(-1), Vector3d::Constant(1));
    const Vector3d p = uniformIn(rng, Vector3d::Constant(-2), Vector3d::Constant(2));
    ASSERT_NEAR(augment::pointTriangleDistanceSquared(p, A, B, C),
                (closestOnTriangle(p, A, B, C) - p).squaredNorm(), 1e-12);
  }
}

class SdfCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("augscope_sdf_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    meshes_.push_back(box({-0.2, -0.1, 0}, {0.1, 0.3, 0.25}));
    meshes_.push_back(sphere(Vector3d(0.2, 0.2, 0.2), 0.1, 16, 8));
    settings_.resolution = 0.02;
    settings_.min = Vector3d(-0.4, -0.3, -0.1);
    settings_.max = Vector3d(0.4, 0.5, 0.5);
  }
  void TearDown() override { fs::remove_all(dir_); }
  SignedDistanceField load(augment::SdfBuildStats* stats) {
    return augment::cachedSdf(pointers(meshes_), settings_, dir_, stats);
  }
  fs::path dir_;
  std::vector<TriangleMesh> meshes_;
  SdfSettings settings_;
};

void expectIdentical(const SignedDistanceField& a, const SignedDistanceField& b) {
  EXPECT_EQ(a.dims, b.dims);
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_EQ(a.resolution, b.resolution);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(float)), 0);
}

TEST_F(SdfCache, SecondCallLoadsIdenticalValues) {
  augment::SdfBuildStats first, second;
  const SignedDistanceField built = load(&first);
  EXPECT_FALSE(first.from_cache);
  EXPECT_TRUE(first.cache_written);
  EXPECT_TRUE(fs::exists(first.cache_file));
  EXPECT_EQ(first.cache_file.filename().string().rfind("sdf-", 0), 0u);
  const SignedDistanceField loaded = load(&second);
  EXPECT_TRUE(second.from_cache);
  EXPECT_FALSE(second.cache_rejected);
  EXPECT_EQ(second.cache_file, first.cache_file);
  expectIdentical(built, loaded);
  expectIdentical(built, augment::buildSdf(pointers(meshes_), settings_));
  // Nothing but the cache file in the folder (the temporary was renamed).
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_F(SdfCache, KeyDependsOnMeshesAndSettings) {
  const uint64_t key = augment::sdfKey(pointers(meshes_), settings_);
  EXPECT_EQ(key, augment::sdfKey(pointers(meshes_), settings_));
  SdfSettings finer = settings_;
  finer.resolution = 0.01;
  EXPECT_NE(key, augment::sdfKey(pointers(meshes_), finer));
  std::vector<TriangleMesh> moved = meshes_;
  moved[0].vertices[3].x() += 1e-9;
  EXPECT_NE(key, augment::sdfKey(pointers(moved), settings_));
  EXPECT_NE(key, augment::sdfKey({&meshes_[1], &meshes_[0]}, settings_));
}

TEST_F(SdfCache, CorruptOrTruncatedFileIsRebuilt) {
  augment::SdfBuildStats stats;
  const SignedDistanceField reference = load(&stats);
  const fs::path file = stats.cache_file;
  const auto size = fs::file_size(file);
  const auto corrupt = [&](const std::function<void()>& damage, const char* what) {
    SCOPED_TRACE(what);
    damage();
    augment::SdfBuildStats s;
    const SignedDistanceField again = load(&s);
    EXPECT_FALSE(s.from_cache);
    EXPECT_TRUE(s.cache_rejected);
    EXPECT_TRUE(s.cache_written);
    expectIdentical(reference, again);
    EXPECT_EQ(fs::file_size(file), size);  // rewritten whole
    augment::SdfBuildStats after;
    load(&after);
    EXPECT_TRUE(after.from_cache);
  };
  corrupt([&] { fs::resize_file(file, size - 100); }, "truncated");
  corrupt([&] { fs::resize_file(file, size + 4); }, "trailing bytes");
  corrupt(
      [&] {
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(size / 2));
        f.put('\x5a');
        f.put('\xa5');
      },
      "flipped value bytes");
  corrupt([&] { std::ofstream(file, std::ios::binary) << "AUGSDF"; }, "header only");
  corrupt(
      [&] {
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(8);
        f.put('\x7f');  // format version
      },
      "wrong version");
}

TEST_F(SdfCache, EmptyCacheDirDisablesCaching) {
  augment::SdfBuildStats stats;
  augment::cachedSdf(pointers(meshes_), settings_, fs::path(), &stats);
  EXPECT_FALSE(stats.from_cache);
  EXPECT_FALSE(stats.cache_written);
  EXPECT_TRUE(stats.cache_file.empty());
  EXPECT_FALSE(fs::exists(dir_));
}

TEST_F(SdfCache, SceneSdfUsesTheEnvironmentMeshes) {
  augment::Scene scene;
  scene.sdf = settings_;
  for (size_t m = 0; m < meshes_.size(); ++m) {
    augment::EnvironmentMesh env;
    env.name = "part" + std::to_string(m);
    env.mesh = meshes_[m];
    scene.environment.push_back(env);
  }
  augment::SdfBuildStats a, b;
  const SignedDistanceField built = augment::sceneSdf(scene, dir_, &a);
  const SignedDistanceField loaded = augment::sceneSdf(scene, dir_, &b);
  EXPECT_FALSE(a.from_cache);
  EXPECT_TRUE(b.from_cache);
  expectIdentical(built, loaded);
  expectIdentical(built, load(&a));
  EXPECT_LT(built.value(Vector3d(-0.05, 0.1, 0.12)), -0.09);  // inside the box, 10 cm deep
}

TEST(SdfCacheDir, EnvironmentPrecedence) {
  const testing_common::ScopedEnv cache("AUGSCOPE_CACHE", "/tmp/a"),
      xdg("XDG_CACHE_HOME", "/tmp/x"), home("HOME", "/tmp/h");
  EXPECT_EQ(augment::defaultSdfCacheDir(), fs::path("/tmp/a"));
  ::unsetenv("AUGSCOPE_CACHE");
  EXPECT_EQ(augment::defaultSdfCacheDir(), fs::path("/tmp/x/augscope"));
  ::unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(augment::defaultSdfCacheDir(), fs::path("/tmp/h/.cache/augscope"));
}

// The engine bay's field, fingerprinted. A change to the construction that changes these numbers
// must bump kSdfAlgorithmVersion in augment/sdf.cpp (so caches built by older code are not reused:
// a stale cache once gave different evaluation numbers from a fresh build) and then update them.
TEST_F(EngineBaySdf, FingerprintMatchesTheAlgorithmVersion) {
  double sum = 0, weighted = 0;
  for (size_t i = 0; i < sdf_->values.size(); ++i) {
    sum += sdf_->values[i];
    weighted += sdf_->values[i] * static_cast<double>(i % 97 + 1);
  }
  std::printf("fingerprint: sum %.17g weighted %.17g\n", sum, weighted);
  constexpr double kSum = 326273.8472800976, kWeighted = 15987505.874309603;  // version 2
  EXPECT_NEAR(sum, kSum, 1e-9 * std::abs(kSum) + 1e-6);
  EXPECT_NEAR(weighted, kWeighted, 1e-9 * std::abs(kWeighted) + 1e-6);
}

}  // namespace
