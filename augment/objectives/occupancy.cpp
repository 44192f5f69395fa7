#include "augment/objectives/occupancy.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "augment/scene.h"
#include "augment/simd_points.h"

namespace augment {

OccupancyObjective OccupancyObjective::make(const ObjectiveInputs& in) {
  const Scene& s = in.scene;
  return OccupancyObjective(in.sdf, in.moved, s.rope.radius + s.occupancy.contact_margin,
                            s.occupancy.penetration_tolerance);
}

namespace {

// The memo's test: the point has not moved farther from where it was last queried than the radius
// within which its outcome cannot change. It only decides what to skip, never a result.
bool canSkip(const Eigen::Vector3d& p, const SdfQueryMemo& memo, size_t k) {
  return memo.radius2[k] > 0 && (p - memo.at[k]).squaredNorm() < memo.radius2[k];
}

// From position k on, with m points listed so far.
size_t listPendingScalar(const Eigen::Vector3d* points, size_t k, size_t n, SdfQueryMemo& memo,
                         size_t m) {
  for (; k < n; ++k) {
    memo.pending[m] = static_cast<int>(k);
    m += !canSkip(points[k], memo, k);
  }
  return m;
}

#if defined(__x86_64__)
// Four points per step: points and memo.at are both arrays of x, y, z triples, so three loads of
// each hold four points in the same layout; the squared components are regrouped per axis
// (toLanes, simd_points.h). (A sum in another order than squaredNorm's can only move a skip
// decision by rounding, which changes no result.)
[[gnu::target("avx2")]] size_t listPendingAvx2(const Eigen::Vector3d* points, size_t n,
                                               SdfQueryMemo& memo) {
  const double* p = points[0].data();
  const double* at = memo.at[0].data();
  const double* r2 = memo.radius2.data();
  int* pending = memo.pending.data();
  size_t m = 0, k = 0;
  for (; k + 4 <= n; k += 4) {
    __m256d s[3];
    for (int j = 0; j < 3; ++j) {
      const __m256d d =
          _mm256_sub_pd(_mm256_loadu_pd(p + 3 * k + 4 * j), _mm256_loadu_pd(at + 3 * k + 4 * j));
      s[j] = _mm256_mul_pd(d, d);
    }
    const FourPoints sq = toLanes(s[0], s[1], s[2]);
    const __m256d norm2 = _mm256_add_pd(_mm256_add_pd(sq.x, sq.y), sq.z);
    const __m256d r = _mm256_loadu_pd(r2 + k);
    const __m256d skip = _mm256_and_pd(_mm256_cmp_pd(r, _mm256_setzero_pd(), _CMP_GT_OQ),
                                       _mm256_cmp_pd(norm2, r, _CMP_LT_OQ));
    const int lanes = _mm256_movemask_pd(skip);
    for (int lane = 0; lane < 4; ++lane) {
      pending[m] = static_cast<int>(k) + lane;
      m += !(lanes >> lane & 1);
    }
  }
  return listPendingScalar(points, k, n, memo, m);  // the last partial group
}
#endif

// The positions k < n of points[k] that the memo cannot skip, in order, into memo.pending (room for
// n). Returns how many.
size_t listPending(const Eigen::Vector3d* points, size_t n, SdfQueryMemo& memo) {
#if defined(__x86_64__)
  if (cpuHasAvx2()) return listPendingAvx2(points, n, memo);
#endif
  return listPendingScalar(points, 0, n, memo, 0);
}

}  // namespace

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
  // Pass 1: the points the memo cannot skip, in order: positions k in memo.pending, their points
  // in point_index.
  const size_t n = dense.size();
  memo.pending.resize(n);
  size_t m = 0;
  const int* point_index = memo.pending.data();
  if (n > 0 && dense.front() == 0 && dense.back() == static_cast<int>(n) - 1) {
    m = listPending(q.points.data(), n, memo);  // dense is 0..n−1, the layout's first block
  } else {
    memo.pending_points.resize(n);
    for (size_t k = 0; k < n; ++k) {
      const bool skip = canSkip(q.points[dense[k]], memo, k);
      memo.pending[m] = static_cast<int>(k);
      memo.pending_points[m] = dense[k];
      m += !skip;
    }
    point_index = memo.pending_points.data();
  }
  // Pass 2: their SDF values, gradients and cells, four at a time where the CPU allows.
  const SdfSamples& samples = memo.samples;
  sampleSdf(sampler, q.points.data(), point_index, m, &memo.samples);
  // Pass 3: costs and gradients in point order, so the sums are the same as one point at a time.
  for (size_t s = 0; s < m; ++s) {
    const size_t k = memo.pending[s];
    const int i = point_index[s];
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
