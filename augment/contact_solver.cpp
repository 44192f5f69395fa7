// ContactSolver: target projection, path increments, Gauss–Newton corrections and bisection at the
// edge of the feasible set (contact_solver.h).
#include "augment/contact_solver.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <vector>

#include "augment/sdf_batch.h"

namespace augment {

namespace {

constexpr double kFeasibleSlack = 5e-4;  // metres below `lowest` that still count as feasible
constexpr double kHeldSlack = 0.002;     // metres a held point may come closer than its clearance
constexpr double kMaxStep = 0.02;        // metres (rotations times ℓ) per Gauss–Newton step

using Row6 = Eigen::Matrix<double, 1, 6>;

Row6 pointRow(const Eigen::Vector3d& g_q, const Eigen::Vector3d& q, const Eigen::Vector3d& c) {
  Row6 row;
  row << g_q.transpose(), (q - c).cross(g_q).transpose();
  return row;
}

// The least-squares system of step 2 at q, accumulated as JᵀJ and Jᵀr.
struct Normal {
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  Vector6d Jtr = Vector6d::Zero();
  double cost = 0;  // ½ |r|²
  void add(const Row6& row, double r) {
    JtJ += row.transpose() * row;
    Jtr += row.transpose() * r;
    cost += 0.5 * r * r;
  }
};

// Feasibility counts at q (step 3).
struct Feasibility {
  int flips = 0, penetrations = 0, support_changes = 0, held_too_close = 0;
  double bbox = 0, dmin = 0;
};

class Corrector {
 public:
  Corrector(const AugmentationProblem& p) : p_(p), sampler_(*p.sdf) {
    const OccupancyObjective& occ = p.objectives.occupancy;
    const double radius = p.scene->rope.radius;
    const double guard = 0.5 * p.scene->acceptance.max_tube_penetration;
    for (size_t k = 0; k < p.moved.dense.size(); ++k) {
      Eigen::Vector3d n;
      p.sdf->value(p.moved.points[p.moved.dense[k]], &n);
      up_.push_back(n.norm() > 0 ? n.normalized().z() : 0.0);
      occupied_.push_back(occ.original_sdf[k] < occ.threshold);
      lowest_.push_back(std::min(occ.original_sdf[k], radius) - guard);
    }
    for (size_t s = 0; s < p.original.states.size(); ++s) {
      for (int g = 0; g < 2; ++g) {
        const int i = p.moved.layout.ropeIndex(static_cast<int>(s), p.held[g]);
        held_.push_back({i, std::min(p.sdf->value(p.moved.points[i]), kHandReach)});
      }
    }
  }

  Normal normal(const TransformedPoints& q) const {
    const ObjectiveSet& o = p_.objectives;
    const OccupancyObjective& occ = o.occupancy;
    Normal sys;
    const SdfSamples& dense = sampleDense(q);
    for (size_t k = 0; k < p_.moved.dense.size(); ++k) {
      const int i = p_.moved.dense[k];
      const Eigen::Vector3d g = dense.gradient(k);
      const double s = dense.value[k];
      const bool now = s < occ.threshold;
      if (occupied_[k] && !now) sys.add(pointRow(g, q.points[i], q.centroid), s - occ.threshold);
      if (!occupied_[k] && now) sys.add(pointRow(-g, q.points[i], q.centroid), occ.threshold - s);
      if (s < lowest_[k]) sys.add(pointRow(-g, q.points[i], q.centroid), lowest_[k] - s);
    }
    for (const Held& h : held_) {
      Eigen::Vector3d g;
      const double s = p_.sdf->value(q.points[h.point], &g);
      if (s < h.clearance) sys.add(pointRow(-g, q.points[h.point], q.centroid), h.clearance - s);
    }
    const double wb = std::sqrt(o.weights[kBboxObjective]);
    for (int i : p_.moved.rope) {
      for (int a = 0; a < 3; ++a) {
        const double above = q.points[i][a] - o.bbox.workspace.max[a];
        const double below = o.bbox.workspace.min[a] - q.points[i][a];
        if (above <= 0 && below <= 0) continue;
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(a) * (above > 0 ? wb : -wb);
        sys.add(pointRow(e, q.points[i], q.centroid), above > 0 ? above * wb : below * wb);
      }
    }
    {
      const DeltaMinDistanceObjective& dm = o.delta_min_distance;
      Eigen::Vector3d g;
      const double s = p_.sdf->value(q.points[dm.point], &g);
      const double wd = std::sqrt(o.weights[kDeltaMinDistanceObjective]);
      const double change = s - dm.original_sdf;
      const double excess =
          std::abs(change) - kDminBand * p_.scene->acceptance.max_delta_min_distance;
      if (excess > 0)
        sys.add(pointRow(wd * g, q.points[dm.point], q.centroid),
                wd * std::copysign(excess, change));
    }
    double valid_cost = 0;
    Vector6d valid_gradient = Vector6d::Zero();
    o.valid.evaluate(q, &valid_cost, &valid_gradient, nullptr);
    const double r = std::sqrt(std::max(0.0, o.weights[kValidObjective] * valid_cost));
    if (r > 1e-12) sys.add(o.weights[kValidObjective] * valid_gradient.transpose() / (2 * r), r);
    return sys;
  }

  Feasibility feasibility(const TransformedPoints& q) const {
    const ObjectiveSet& o = p_.objectives;
    const OccupancyObjective& occ = o.occupancy;
    Feasibility f;
    const SdfSamples& dense = sampleDense(q);
    for (size_t k = 0; k < p_.moved.dense.size(); ++k) {
      const Eigen::Vector3d g = dense.gradient(k);
      const double s = dense.value[k];
      const bool now = s < occ.threshold;
      if (now != occupied_[k]) ++f.flips;
      if (s < lowest_[k] - kFeasibleSlack) ++f.penetrations;
      if (now && occupied_[k] && g.norm() > 0 &&
          std::abs(g.normalized().z() - up_[k]) > kSupportChange) {
        ++f.support_changes;
      }
    }
    for (const Held& h : held_) {
      if (p_.sdf->value(q.points[h.point]) < h.clearance - kHeldSlack) ++f.held_too_close;
    }
    o.bbox.evaluate(q, &f.bbox, nullptr, nullptr);
    f.dmin = std::abs(o.delta_min_distance.change(q));
    return f;
  }

  bool feasible(const TransformedPoints& q) const {
    const AcceptanceThresholds& a = p_.scene->acceptance;
    const Feasibility f = feasibility(q);
    const int half = a.max_occupancy_flips / 2;
    return f.flips <= half && f.penetrations == 0 && f.support_changes <= half &&
           f.held_too_close == 0 && f.bbox <= a.max_bbox_violation &&
           f.dmin <= a.max_delta_min_distance;
  }

 private:
  // The SDF and its gradient at every densified point of q, four points at a time where the CPU
  // allows (the same bits as SignedDistanceField::value, sdf_batch.h).
  const SdfSamples& sampleDense(const TransformedPoints& q) const {
    const std::vector<int>& dense = p_.moved.dense;
    sampleSdf(sampler_, q.points.data(), dense.data(), dense.size(), &samples_);
    return samples_;
  }

  const AugmentationProblem& p_;
  SdfSampler sampler_;
  mutable SdfSamples samples_;  // sampleDense's buffer (a Corrector serves one solve, one thread)
  std::vector<double> up_;      // n · ẑ of each original densified point
  std::vector<char> occupied_;  // O(p) of each original densified point
  // The lowest SDF each densified point may take: the tube may not sink deeper than the
  // original (or the surface) by more than half the acceptance's tube tolerance.
  std::vector<double> lowest_;
  // The held rope points and the clearance each keeps: its original SDF, at most kHandReach.
  struct Held {
    int point;
    double clearance;
  };
  std::vector<Held> held_;
};

// The gravity subgroup's directions in the tangent: t_x, t_y, t_z and ω_z (scale-free).
Eigen::Matrix<double, 6, 4> gravityBasis() {
  Eigen::Matrix<double, 6, 4> G = Eigen::Matrix<double, 6, 4>::Zero();
  G(0, 0) = G(1, 1) = G(2, 2) = G(5, 3) = 1;
  return G;
}

}  // namespace

double metricLength(const MovedPoints& moved) {
  double l2 = 0;
  for (const Eigen::Vector3d& p : moved.points) l2 += (p - moved.centroid).squaredNorm();
  return std::sqrt(l2 / std::max<size_t>(1, moved.points.size()));
}

RigidTransform projectTarget(const AugmentationProblem& problem, const RigidTransform& X_target) {
  const MovedPoints& moved = problem.moved;
  const double theta = problem.objectives.occupancy.threshold;
  const double ell = metricLength(moved);
  // The gravity subgroup in scaled coordinates: t_x, t_y, t_z and ℓ ω_z.
  const Eigen::Matrix<double, 6, 4> G = gravityBasis();
  std::vector<Eigen::Matrix<double, 1, 4>> rows;
  for (int i : moved.dense) {
    Eigen::Vector3d n;
    if (problem.sdf->value(moved.points[i], &n) >= theta || n.norm() == 0) continue;
    Row6 row = pointRow(n.normalized(), moved.points[i], moved.centroid);
    row.tail<3>() /= ell;  // J S⁻¹
    rows.push_back(row * G);
  }
  Vector6d scaled = X_target.tangent();
  scaled.tail<3>() *= ell;  // S ξ
  Eigen::Vector4d y = G.transpose() * scaled;
  if (!rows.empty()) {
    Eigen::Matrix<double, Eigen::Dynamic, 4> J(static_cast<int>(rows.size()), 4);
    for (size_t r = 0; r < rows.size(); ++r) J.row(static_cast<int>(r)) = rows[r];
    const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 4>> svd(J, Eigen::ComputeFullV);
    const double n_dense = static_cast<double>(moved.dense.size());
    for (int k = 0; k < svd.singularValues().size(); ++k) {
      const double sigma = svd.singularValues()[k];
      if (sigma * sigma / n_dense <= kBlockedShare) continue;
      const Eigen::Vector4d v = svd.matrixV().col(k);
      y -= v * v.dot(y);
    }
  }
  Vector6d xi = G * y;
  xi.tail<3>() /= ell;
  return RigidTransform::fromTangent(xi);
}

RigidTransform solveTransformKeepingContacts(const AugmentationProblem& problem,
                                             const RigidTransform& X_target, Trace* trace,
                                             const ContactSolverSettings& settings) {
  ObjectiveSet objectives = problem.objectives;
  objectives.target = TargetObjective(X_target);
  const Corrector corrector(problem);
  const RigidTransform X_path_end = projectTarget(problem, X_target);
  const double ell = metricLength(problem.moved);
  const Eigen::Matrix<double, 6, 4> G = gravityBasis();

  TransformedPoints q;
  Evaluation eval;
  int iteration = 0;
  auto record = [&](const RigidTransform& X, TracePhase phase, int outer, int inner,
                    double step_size) {
    if (!trace) return;
    q.set(problem.moved, X);
    evaluateObjectives(objectives, q, trace->contributions, &eval);
    trace->steps.push_back(traceStep(iteration++, outer, inner, phase, X, eval, step_size));
  };

  // Gauss–Newton from X with a trust region and backtracking: a step longer than kMaxStep (in
  // the metric S) is shortened, and one that does not lower ½|r|² is halved up to 4 times.
  auto correct = [&](RigidTransform X, int outer) {
    q.set(problem.moved, X);
    Normal sys = corrector.normal(q);
    for (int i = 0; i < settings.correction_steps && sys.cost > 0; ++i) {
      // In the gravity subgroup too: a tilt would fix a residual by unsettling the rope.
      Eigen::Matrix4d A = G.transpose() * sys.JtJ * G;
      A.diagonal().array() += settings.damping;
      Vector6d delta = G * (-A.ldlt().solve(G.transpose() * sys.Jtr));
      if (!delta.allFinite()) break;
      const double length = std::hypot(delta.head<3>().norm(), ell * delta.tail<3>().norm());
      if (length > kMaxStep) delta *= kMaxStep / length;
      bool improved = false;
      for (int halving = 0; halving < 5 && !improved; ++halving, delta *= 0.5) {
        const RigidTransform trial = perturbLeft(X, delta);
        q.set(problem.moved, trial);
        Normal trial_sys = corrector.normal(q);
        if (trial_sys.cost < sys.cost) {
          X = trial;
          sys = std::move(trial_sys);
          improved = true;
          record(X, TracePhase::kDescent, outer, i, 1.0);
        }
      }
      if (!improved || delta.norm() < 1e-6) break;
    }
    return X;
  };
  auto feasible = [&](const RigidTransform& X) {
    q.set(problem.moved, X);
    return corrector.feasible(q);
  };

  RigidTransform X;  // the last feasible transform
  RigidTransform from = X, to = X_path_end;
  int steps = settings.path_steps, slides = 0, outer = 0;
  const Eigen::Vector4d unscale(1, 1, 1, 1 / ell);  // scaled G coordinates [t; ℓ ω_z] -> G's
  for (int k = 1; k <= steps; ++k, ++outer) {
    const double s = double(k) / steps;
    const RigidTransform on_path = interpolate(from, to, s);
    record(on_path, TracePhase::kTarget, outer, 0, 1.0 / steps);
    RigidTransform candidate = correct(on_path, outer);
    if (feasible(candidate)) {
      X = candidate;
      continue;
    }
    // Bisect between the last feasible transform and this increment.
    double lo = 0, hi = 1;
    const RigidTransform edge_from = X;
    for (int b = 0; b < settings.bisections; ++b) {
      const double mid = 0.5 * (lo + hi);
      const RigidTransform probe = correct(interpolate(edge_from, on_path, mid), outer);
      if (feasible(probe)) {
        lo = mid;
        X = probe;
      } else {
        hi = mid;
      }
    }
    if (slides == settings.slides) break;
    // Slide (step 4): the rest of the way without the direction the infeasible increment's
    // residuals constrain most.
    q.set(problem.moved, candidate);
    const Normal sys = corrector.normal(q);
    const Eigen::Matrix4d A =
        unscale.asDiagonal() * (G.transpose() * sys.JtJ * G) * unscale.asDiagonal();
    if (!(A.trace() > 0)) break;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(A);  // ascending eigenvalues
    const Eigen::Vector4d v = eigen.eigenvectors().col(3);
    Eigen::Vector4d d = G.transpose() * difference(X, X_path_end);
    d[3] *= ell;
    d -= v * v.dot(d);
    if (!(d.norm() >= kMinSlide)) break;
    from = X;
    to = perturbLeft(X, G * unscale.cwiseProduct(d));
    steps -= k - 1;  // the increments left
    k = 0;
    ++slides;
  }
  if (trace && !trace->steps.empty() &&
      (trace->steps.back().X.R != X.R || trace->steps.back().X.t != X.t)) {
    record(X, TracePhase::kDescent, trace->steps.back().outer, trace->steps.back().inner + 1, 0.0);
  }
  return X;
}

}  // namespace augment
