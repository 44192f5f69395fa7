// RobotCollision: link meshes prepared for FCL, their clearance samples, and the link checks.
#include "augment/robot_collision.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>

#include "augment/exact_check.h"
#include "augment/mesh_shapes.h"
#include "core/input_error.h"

namespace augment {

namespace {

TriangleMesh sphereMesh(double radius) {
  TriangleMesh m;
  const int rings = kPrimitiveSegments / 2, sides = kPrimitiveSegments;
  m.vertices.emplace_back(0, 0, -radius);
  for (int r = 1; r < rings; ++r) {
    const double polar = M_PI * r / rings;
    for (int s = 0; s < sides; ++s) {
      const double a = 2 * M_PI * s / sides;
      m.vertices.emplace_back(radius * std::sin(polar) * std::cos(a),
                              radius * std::sin(polar) * std::sin(a), -radius * std::cos(polar));
    }
  }
  m.vertices.emplace_back(0, 0, radius);
  const int last = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int r, int s) { return 1 + (r - 1) * sides + (s % sides); };
  for (int s = 0; s < sides; ++s) {
    m.triangles.emplace_back(0, ring(1, s + 1), ring(1, s));
    m.triangles.emplace_back(last, ring(rings - 1, s), ring(rings - 1, s + 1));
    for (int r = 1; r + 1 < rings; ++r) {
      m.triangles.emplace_back(ring(r, s), ring(r, s + 1), ring(r + 1, s + 1));
      m.triangles.emplace_back(ring(r, s), ring(r + 1, s + 1), ring(r + 1, s));
    }
  }
  return m;
}

// Vertices plus a barycentric grid on every triangle with at most `spacing` between samples.
// *reach receives a distance within which every point of the surface has a sample: the grid of
// triangle t with longest edge L_t cuts it into n_t² copies of t scaled by 1/n_t (n_t =
// ⌈L_t / spacing⌉), whose corners are all samples, so *reach = max_t (L_t / n_t) / √3 (the lemma
// at gridCertifiesClear).
std::vector<Eigen::Vector3d> surfaceSamples(const TriangleMesh& mesh, double spacing,
                                            double* reach) {
  std::vector<Eigen::Vector3d> out = mesh.vertices;
  *reach = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]],
                          &c = mesh.vertices[t[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = static_cast<int>(std::ceil(longest / spacing));
    if (n > 0) *reach = std::max(*reach, longest / n / std::sqrt(3.0));
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const int k = n - i - j;
        if ((i == n) || (j == n) || (k == n)) continue;  // corners are vertices already
        out.push_back((i * a + j * b + k * c) / n);
      }
    }
  }
  return out;
}

}  // namespace

std::string LinkCollision::describe(const EnvironmentGeometry& env, double margin) const {
  char buffer[200];
  if (distance < 0) {
    std::snprintf(buffer, sizeof buffer, "%s inside %s by %.1f mm", link.c_str(),
                  env.partName(part).c_str(), -1000 * distance);
  } else {
    std::snprintf(buffer, sizeof buffer, "%s within %.1f mm of %s (margin %.1f mm)", link.c_str(),
                  1000 * distance, env.partName(part).c_str(), 1000 * margin);
  }
  return buffer;
}

struct RobotCollision::Impl {
  const RobotModel* robot = nullptr;
  const EnvironmentGeometry* env = nullptr;
  std::vector<VisualGeometry> geometry;  // RobotModel::collisionGeometry order
  std::vector<std::shared_ptr<const EnvironmentGeometry::MeshModel>> models;  // per geometry
  std::vector<std::vector<Eigen::Vector3d>> samples_L;  // per geometry, in the link frame
  // The certified grid filter (gridCertifiesClear); grid null: none.
  const SignedDistanceField* grid = nullptr;
  std::vector<std::vector<Eigen::Vector3d>> samples_G;  // per geometry, in its own frame
  std::vector<double> sample_reach;                     // per geometry (surfaceSamples)
  std::vector<Eigen::Vector3d> centre_G;                // per geometry: its bounding box's centre
  std::vector<double> radius;                           // per geometry: max |vertex − centre|

  bool gridCertifiesClear(size_t i, const SdfSampler& sampler, const Eigen::Isometry3d& X_WG,
                          double margin) const;
};

// The certified grid filter: whether the SDF grid proves geometry i at X_WG farther than `margin`
// from the environment, so that FCL would find it clear too (meshDistance ≥ margin) and need not
// run.
//
// Let φ be the exact signed distance of the environment (environment_geometry.h; 1-Lipschitz) and
// g the grid's interpolant. Inside the grid's centre box |g − φ| ≤ B = gridErrorBound (the bound
// the exact tube check rests on, exact_check.h), so φ(x) ≥ g(x) − B at a point x there.
// Lemma: every point y of a triangle whose edges are at most e lies within e/√3 of one of its
// corners. (The angles the three edges subtend at y sum to 2π, so one edge, of length l ≤ e with
// ends at distances a and b from y, subtends at least 2π/3, and the law of cosines gives
// l² ≥ a² + b² + ab ≥ 3 min(a, b)².) By the lemma every point y of the link's surface lies within
// ρ = sample_reach of a sample x (surfaceSamples), hence φ(y) ≥ φ(x) − ρ ≥ g(x) − B − ρ.
// So if g(x) > margin + B + ρ at every sample, and every sample lies in the centre box, then
// φ(y) > margin on the whole surface: every point of every link triangle is outside the
// environment and more than margin from each of its triangles. FCL's triangle–triangle distance
// (meshDistance) then exceeds margin, and collisions() would skip the link: skipping it unchecked
// gives the same result. The same holds with one point and ρ = radius: the bounding sphere of the
// vertices holds the whole mesh (a convex hull of them), which is the one-query test tried first.
// kFilterSlack keeps the margin off by more than the rounding of the sample positions (X_WG · p_G,
// as FCL places the mesh) and of FCL's distances.
namespace {

constexpr double kFilterSlack = 1e-9;

bool insideCentreBox(const SdfSampler& s, const Eigen::Vector3d& p_W) {
  for (int a = 0; a < 3; ++a) {
    const double u = (p_W[a] - s.origin[a]) * s.inv;
    if (!(u > 0 && u < s.hi[a])) return false;  // NaN too
  }
  return true;
}

}  // namespace

bool RobotCollision::Impl::gridCertifiesClear(size_t i, const SdfSampler& sampler,
                                              const Eigen::Isometry3d& X_WG, double margin) const {
  const double clear = margin + gridErrorBound(*grid) + kFilterSlack;
  const Eigen::Vector3d c_W = X_WG * centre_G[i];
  if (insideCentreBox(sampler, c_W) && sampler.value(c_W) > clear + radius[i]) return true;
  const double needed = clear + sample_reach[i];
  for (const Eigen::Vector3d& p_G : samples_G[i]) {
    const Eigen::Vector3d p_W = X_WG * p_G;
    if (!insideCentreBox(sampler, p_W) || !(sampler.value(p_W) > needed)) return false;
  }
  return true;
}

RobotCollision::RobotCollision(const RobotModel& robot, const EnvironmentGeometry& env,
                               const SignedDistanceField* grid)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.robot = &robot;
  m.env = &env;
  m.grid = grid;
  m.geometry = robot.collisionGeometry();
  MeshReads reads;
  for (const VisualGeometry& g : m.geometry) {
    TriangleMesh mesh_G;
    switch (g.kind) {
      case VisualGeometry::Kind::kMesh: {
        mesh_G = reads.scaled(g.mesh, g.size);
        const WatertightReport report = checkWatertight(mesh_G);
        if (!report.watertight()) {
          throw core::InputError(
              robot.urdfPath(), "link '" + g.link + "' mesh " + g.mesh.string() +
                                    " is not watertight (" + std::to_string(report.boundary_edges) +
                                    " boundary, " + std::to_string(report.nonmanifold_edges) +
                                    " non-manifold, " + std::to_string(report.misoriented_edges) +
                                    " misoriented edges)");
        }
        break;
      }
      case VisualGeometry::Kind::kBox:
        addBox(mesh_G, Eigen::Vector3d::Zero(), 0.5 * g.size);
        break;
      case VisualGeometry::Kind::kCylinder:  // along z, centred (the URDF convention)
        addCylinder(mesh_G, Eigen::Vector3d(0, 0, -0.5 * g.size.y()),
                    Eigen::Vector3d(0, 0, 0.5 * g.size.y()), g.size.x());
        break;
      case VisualGeometry::Kind::kSphere:
        mesh_G = sphereMesh(g.size.x());
        break;
    }
    m.models.push_back(env.prepare(mesh_G));
    double reach = 0;
    std::vector<Eigen::Vector3d> samples = surfaceSamples(mesh_G, kClearanceSpacing, &reach);
    const Aabb box = bounds(mesh_G);
    const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
    double radius = 0;
    for (const Eigen::Vector3d& v : mesh_G.vertices) radius = std::max(radius, (v - centre).norm());
    m.samples_G.push_back(samples);
    m.sample_reach.push_back(reach);
    m.centre_G.push_back(centre);
    m.radius.push_back(radius);
    for (Eigen::Vector3d& p : samples) p = g.X_LG * p;
    // Cell by cell (then in sampling order), so that clearance IK's skip groups are whole cells
    // (IkClearance::lipschitz_radius).
    const auto cell = [](const Eigen::Vector3d& p) {
      return (p / kClearanceGroupCell).array().floor().cast<int>().eval();
    };
    std::stable_sort(
        samples.begin(), samples.end(), [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
          const auto ca = cell(a), cb = cell(b);
          return std::lexicographical_compare(ca.data(), ca.data() + 3, cb.data(), cb.data() + 3);
        });
    m.samples_L.push_back(std::move(samples));
  }
}

RobotCollision::RobotCollision(RobotCollision&&) noexcept = default;
RobotCollision& RobotCollision::operator=(RobotCollision&&) noexcept = default;
RobotCollision::~RobotCollision() = default;

const EnvironmentGeometry& RobotCollision::environment() const {
  return *impl_->env;
}

std::vector<LinkCollision> RobotCollision::collisions(const std::vector<double>& joints,
                                                      double margin) const {
  const Impl& m = *impl_;
  const std::vector<Eigen::Isometry3d> X_WG = m.robot->collisionPoses(joints);
  std::vector<LinkCollision> out;
  const std::optional<SdfSampler> sampler =
      m.grid ? std::optional<SdfSampler>(*m.grid) : std::nullopt;
  for (size_t i = 0; i < m.geometry.size(); ++i) {
    if (sampler && m.gridCertifiesClear(i, *sampler, X_WG[i], margin)) continue;
    const GeometryHit hit = m.env->meshDistance(*m.models[i], X_WG[i], margin);
    if (hit.distance >= margin) continue;
    // One entry per link: the closest of its geometries.
    auto same = std::find_if(out.begin(), out.end(),
                             [&](const LinkCollision& c) { return c.link == m.geometry[i].link; });
    if (same == out.end()) {
      out.push_back({m.geometry[i].link, hit.part, hit.distance});
    } else if (hit.distance < same->distance) {
      same->part = hit.part;
      same->distance = hit.distance;
    }
  }
  std::sort(out.begin(), out.end(), [](const LinkCollision& a, const LinkCollision& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.link < b.link);
  });
  return out;
}

std::vector<bool> RobotCollision::certifiedClear(const std::vector<double>& joints,
                                                 double margin) const {
  const Impl& m = *impl_;
  std::vector<bool> out(m.geometry.size(), false);
  if (!m.grid) return out;
  const std::vector<Eigen::Isometry3d> X_WG = m.robot->collisionPoses(joints);
  const SdfSampler sampler(*m.grid);
  for (size_t i = 0; i < m.geometry.size(); ++i) {
    out[i] = m.gridCertifiesClear(i, sampler, X_WG[i], margin);
  }
  return out;
}

IkClearance RobotCollision::clearance(const SignedDistanceField& sdf, double margin) const {
  const Impl& m = *impl_;
  IkClearance c;
  c.margin = margin;
  for (size_t i = 0; i < m.geometry.size(); ++i) {
    if (m.robot->armOfLink(m.geometry[i].link) < 0) continue;  // the arms' joints cannot move it
    c.links.push_back({m.geometry[i].link, m.samples_L[i]});
  }
  // SdfSampler: the same values as sdf.value, without reloading the field's constants per query.
  const SdfSampler sampler(sdf);
  c.distance = [sampler](const Eigen::Vector3d& p_W, Eigen::Vector3d* gradient_W) {
    return sampler.value(p_W, gradient_W);
  };
  if (sdf.lipschitz.global > 0) {
    const SdfLipschitz* bounds = &sdf.lipschitz;
    c.lipschitz_radius = [sampler, bounds](const Eigen::Vector3d& p_W, double reach) {
      return lipschitzRadius(sampler, *bounds, p_W, reach);
    };
  }
  return c;
}

CollisionFreeIk solveIkCollisionFree(const RobotModel& robot, const RobotCollision* collision,
                                     const SignedDistanceField& sdf,
                                     const std::array<Eigen::Vector3d, 2>& targets_W,
                                     const std::vector<double>& seed, double tolerance,
                                     double margin, int attempts, const IkOptions& options) {
  CollisionFreeIk out;
  out.ik = robot.solveIk(targets_W, seed, tolerance, options);
  out.starts = 1;
  if (!collision) return out;
  out.collisions = collision->collisions(out.ik.joints, margin);
  if (out.collisions.empty() && out.ik.success) return out;
  const IkClearance clearance = collision->clearance(sdf, margin);
  const std::vector<double> home = robot.homeJoints();
  const std::vector<JointInfo>& joints = robot.joints();
  IkOptions with_clearance = options;
  with_clearance.max_iterations = std::max(options.max_iterations, 120);
  for (int attempt = 0; attempt + 1 < attempts; ++attempt) {
    std::vector<double> start = attempt == 0 ? seed : home;
    if (attempt >= 2) {
      std::uint64_t state = 0xc0111de5ULL + static_cast<std::uint64_t>(attempt);
      for (size_t j = 0; j < joints.size(); ++j) {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        const double u = static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
        const double target = joints[j].lower + u * (joints[j].upper - joints[j].lower);
        start[j] += 0.5 * (target - start[j]);
      }
    }
    const IkResult candidate =
        robot.solveIk(targets_W, start, tolerance, with_clearance, &clearance);
    ++out.starts;
    if (!candidate.success) continue;
    std::vector<LinkCollision> found = collision->collisions(candidate.joints, margin);
    const bool better =
        !out.ik.success || found.empty() ||
        (!out.collisions.empty() && found.front().distance > out.collisions.front().distance);
    if (better) {
      out.ik = candidate;
      out.collisions = std::move(found);
    }
    if (out.collisions.empty()) break;
  }
  return out;
}

}  // namespace augment
