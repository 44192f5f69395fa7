#include "augment/objectives/occupancy.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace augment {

double interpolantLipschitzBound(const SignedDistanceField& sdf) {
  double L2 = 0;
  for (int k = 0; k + 1 < sdf.dims.z(); ++k) {
    for (int j = 0; j + 1 < sdf.dims.y(); ++j) {
      for (int i = 0; i + 1 < sdf.dims.x(); ++i)
        L2 = std::max(L2, cellGradientBoundSquared(sdf, i, j, k));
    }
  }
  return std::sqrt(L2 + 1.0);
}

OccupancyObjective::OccupancyObjective(const SignedDistanceField& field, const MovedPoints& moved,
                                       double theta, double penetration_tolerance)
    : sdf(&field), threshold(theta), tolerance(penetration_tolerance) {
  if (field.lipschitz.global > 0) {
    bounds = std::shared_ptr<const SdfLipschitz>(&field.lipschitz, [](const SdfLipschitz*) {});
  } else {
    bounds = std::make_shared<const SdfLipschitz>(lipschitzBounds(field));
  }
  lipschitz = bounds->global;
  original_sdf.reserve(moved.dense.size());
  for (const int i : moved.dense) original_sdf.push_back(field.value(moved.points[i]));
}

void OccupancyObjective::evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                                  std::vector<PointContribution>* contributions) const {
  double total = 0;
  if (gradient) gradient->setZero();
  const std::vector<int>& dense = q.moved->dense;
  SdfQueryMemo& memo = q.memo;
  if (memo.owner != this || memo.radius2.size() != dense.size()) {
    memo.owner = this;
    memo.at.assign(dense.size(), Eigen::Vector3d::Zero());
    memo.radius2.assign(dense.size(), -1.0);
  }
  // 1e-9: rounding of the distance and of the interpolant, far below any margin that matters.
  const double slack = 1e-9;
  const SdfSampler sampler(*sdf);
  // Pass 1: the points the memo cannot skip, in order (no branch on the outcome).
  const size_t n = dense.size();
  memo.pending.resize(n);
  memo.pending_points.resize(n);
  size_t m = 0;
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d& p = q.points[dense[k]];
    const bool skip = (memo.radius2[k] > 0) & ((p - memo.at[k]).squaredNorm() < memo.radius2[k]);
    memo.pending[m] = static_cast<int>(k);
    memo.pending_points[m] = dense[k];
    m += !skip;
  }
  // Pass 2: their SDF values, gradients and cells, four at a time where the CPU allows.
  const SdfSamples& samples = memo.samples;
  sampleSdf(sampler, q.points.data(), memo.pending_points.data(), m, &memo.samples);
  // Pass 3: costs and gradients in point order, so the sums are the same as one point at a time.
  for (size_t s = 0; s < m; ++s) {
    const size_t k = memo.pending[s];
    const int i = memo.pending_points[s];
    const Eigen::Vector3d& p = q.points[i];
    const double d = samples.value[s];
    const Eigen::Vector3d grad_sdf = samples.gradient(s);
    int cell[3];
    samples.cell(s, cell);
    const double d0 = original_sdf[k];
    const bool was = d0 < threshold, is = d < threshold;
    const bool guarded = d0 >= -tolerance;  // the penetration guard applies to this point
    auto add = [&](double c, const Eigen::Vector3d& g_q, ContributionKind kind) {
      total += c;
      if (gradient) addPointGradient(q, i, g_q, gradient);
      if (contributions) contributions->push_back({i, kind, -g_q});
    };
    bool contributes = false;
    if (was && !is) {
      add(d - threshold, grad_sdf, ContributionKind::kAttract);
      contributes = true;
    }
    if (!was && is) {
      add(threshold - d, -grad_sdf, ContributionKind::kRepel);
      contributes = true;
    }
    if (guarded && d < -tolerance) {
      add(-tolerance - d, -grad_sdf, ContributionKind::kPenetration);
      contributes = true;
    }
    memo.at[k] = p;
    const double reach =
        contributes ? -1.0
                    : std::min(std::abs(d - threshold),
                               guarded ? d + tolerance : std::numeric_limits<double>::infinity()) -
                          slack;
    if (reach > 0) {
      const double r = lipschitzRadiusAtCell(sampler, *bounds, cell, reach);
      memo.radius2[k] = r * r;
    } else {
      memo.radius2[k] = -1.0;
    }
  }
  if (cost) *cost = total;
}

OccupancyCounts OccupancyObjective::count(const TransformedPoints& q) const {
  OccupancyCounts counts;
  const std::vector<int>& dense = q.moved->dense;
  const SdfSampler sampler(*sdf);
  for (size_t k = 0; k < dense.size(); ++k) {
    const double d = sampler.value(q.points[dense[k]]);
    const double d0 = original_sdf[k];
    if (d0 < threshold && !(d < threshold)) ++counts.lost;
    if (!(d0 < threshold) && d < threshold) ++counts.gained;
    if (d < -tolerance && d0 >= -tolerance) ++counts.penetrations;
  }
  return counts;
}

}  // namespace augment
