#include "augment/sdf_batch.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>

#include "augment/sdf.h"
#include "augment/simd_points.h"

namespace augment {

void SdfSamples::resize(size_t n) {
  n = (n + 3) / 4 * 4;  // whole groups of four lanes
  value.resize(n);
  gx.resize(n);
  gy.resize(n);
  gz.resize(n);
  ix.resize(n);
  iy.resize(n);
  iz.resize(n);
}

namespace {

void sampleOne(const SdfSampler& sampler, const Eigen::Vector3d& p, SdfSamples& out, size_t k) {
  Eigen::Vector3d g;
  int cell[3];
  out.value[k] = sampler.value(p, &g, cell);
  out.gx[k] = g.x();
  out.gy[k] = g.y();
  out.gz[k] = g.z();
  out.ix[k] = cell[0];
  out.iy[k] = cell[1];
  out.iz[k] = cell[2];
}

#if defined(__x86_64__)
// Two consecutive floats into the low half.
[[gnu::target("avx2"), gnu::always_inline]] inline __m128 pair(const float* p) {
  return _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
}

// One axis of four points in voxel units: the cell, the fraction t in it, and for
// SdfSampler::valueClamped (sdf.h) the offset (u − c)·h of p outside the centre box and whether p
// is inside along this axis (u == c).
struct AxisLanes {
  __m128i cell;
  __m256d t, off, inside;
};

[[gnu::target("avx2"), gnu::always_inline]] inline __m256d voxelCoordinate(__m256d p, double origin,
                                                                           double inv) {
  return _mm256_mul_pd(_mm256_sub_pd(p, _mm256_set1_pd(origin)), _mm256_set1_pd(inv));
}

// The fast path: 0 < u < dims − 1, so the cell is ⌊u⌋ without clamping.
[[gnu::target("avx2"), gnu::always_inline]] inline AxisLanes insideAxis(__m256d u) {
  AxisLanes a;
  a.cell = _mm256_cvttpd_epi32(u);
  a.t = _mm256_sub_pd(u, _mm256_cvtepi32_pd(a.cell));
  return a;
}

// The general path: c = clamp(u, 0, dims − 1) (NaN → 0), cell min(⌊c⌋, dims − 2).
[[gnu::target("avx2"), gnu::always_inline]] inline AxisLanes clampedAxis(__m256d u,
                                                                         double resolution,
                                                                         double hi, int last_cell) {
  const __m256d h = _mm256_set1_pd(hi), zero = _mm256_setzero_pd();
  const __m256d below_hi = _mm256_blendv_pd(h, u, _mm256_cmp_pd(u, h, _CMP_LT_OQ));
  const __m256d c = _mm256_blendv_pd(zero, below_hi, _mm256_cmp_pd(u, zero, _CMP_GT_OQ));
  AxisLanes a;
  a.cell = _mm_min_epi32(_mm256_cvttpd_epi32(c), _mm_set1_epi32(last_cell));
  a.t = _mm256_sub_pd(c, _mm256_cvtepi32_pd(a.cell));
  a.off = _mm256_mul_pd(_mm256_sub_pd(u, c), _mm256_set1_pd(resolution));
  a.inside = _mm256_cmp_pd(u, c, _CMP_EQ_OQ);
  return a;
}

struct Interpolated {
  __m256d value, g0, g1, g2;  // gradient in voxel units
};

// trilinear() of sdf.h in four lanes, the same expressions. The corners are loaded as four pairs
// along x per lane (two floats are one 8-byte load) and transposed into one vector per corner;
// gathers are slower than this on some CPUs (microcoded on AMD Zen). float → double is exact.
[[gnu::target("avx2"), gnu::always_inline]] inline Interpolated trilinearLanes(const SdfSampler& s,
                                                                               const AxisLanes& x,
                                                                               const AxisLanes& y,
                                                                               const AxisLanes& z) {
  const __m128i at =
      _mm_add_epi32(_mm_add_epi32(x.cell, _mm_mullo_epi32(_mm_set1_epi32(s.sy), y.cell)),
                    _mm_mullo_epi32(_mm_set1_epi32(s.sz), z.cell));
  alignas(16) int base[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(base), at);
  const float* v = s.values;
  const int row[4] = {0, s.sy, s.sz, s.sy + s.sz};  // (y, z) = (0,0), (1,0), (0,1), (1,1)
  __m256d lo[4], hi[4];                             // per row: x = 0, x = 1
  for (int r = 0; r < 4; ++r) {
    const __m128 q0 = pair(v + base[0] + row[r]), q1 = pair(v + base[1] + row[r]);
    const __m128 q2 = pair(v + base[2] + row[r]), q3 = pair(v + base[3] + row[r]);
    const __m128 a = _mm_unpacklo_ps(q0, q1), b = _mm_unpacklo_ps(q2, q3);  // x0 x0 x1 x1
    lo[r] = _mm256_cvtps_pd(_mm_movelh_ps(a, b));
    hi[r] = _mm256_cvtps_pd(_mm_movehl_ps(b, a));
  }
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d tx = x.t, ty = y.t, tz = z.t;
  const __m256d e00 = _mm256_sub_pd(hi[0], lo[0]), e10 = _mm256_sub_pd(hi[1], lo[1]);
  const __m256d e01 = _mm256_sub_pd(hi[2], lo[2]), e11 = _mm256_sub_pd(hi[3], lo[3]);
  const __m256d c00 = _mm256_add_pd(lo[0], _mm256_mul_pd(tx, e00));
  const __m256d c10 = _mm256_add_pd(lo[1], _mm256_mul_pd(tx, e10));
  const __m256d c01 = _mm256_add_pd(lo[2], _mm256_mul_pd(tx, e01));
  const __m256d c11 = _mm256_add_pd(lo[3], _mm256_mul_pd(tx, e11));
  const __m256d f0 = _mm256_sub_pd(c10, c00), f1 = _mm256_sub_pd(c11, c01);
  const __m256d c0 = _mm256_add_pd(c00, _mm256_mul_pd(ty, f0));
  const __m256d c1 = _mm256_add_pd(c01, _mm256_mul_pd(ty, f1));
  const __m256d my = _mm256_sub_pd(one, ty), mz = _mm256_sub_pd(one, tz);
  const __m256d dx0 = _mm256_add_pd(_mm256_mul_pd(my, e00), _mm256_mul_pd(ty, e10));
  const __m256d dx1 = _mm256_add_pd(_mm256_mul_pd(my, e01), _mm256_mul_pd(ty, e11));
  Interpolated r;
  r.g0 = _mm256_add_pd(_mm256_mul_pd(mz, dx0), _mm256_mul_pd(tz, dx1));
  r.g1 = _mm256_add_pd(_mm256_mul_pd(mz, f0), _mm256_mul_pd(tz, f1));
  r.g2 = _mm256_sub_pd(c1, c0);
  r.value = _mm256_add_pd(c0, _mm256_mul_pd(tz, r.g2));
  return r;
}

[[gnu::target("avx2"), gnu::always_inline]] inline void store(
    const __m256d value, const __m256d gx, const __m256d gy, const __m256d gz, const AxisLanes& x,
    const AxisLanes& y, const AxisLanes& z, SdfSamples& out, size_t k) {
  _mm256_storeu_pd(out.value.data() + k, value);
  _mm256_storeu_pd(out.gx.data() + k, gx);
  _mm256_storeu_pd(out.gy.data() + k, gy);
  _mm256_storeu_pd(out.gz.data() + k, gz);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.ix.data() + k), x.cell);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.iy.data() + k), y.cell);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.iz.data() + k), z.cell);
}

// 0 < u < dims − 1 (false for NaN).
[[gnu::target("avx2"), gnu::always_inline]] inline __m256d within(__m256d u, double hi) {
  return _mm256_and_pd(_mm256_cmp_pd(u, _mm256_setzero_pd(), _CMP_GT_OQ),
                       _mm256_cmp_pd(u, _mm256_set1_pd(hi), _CMP_LT_OQ));
}

// valueClamped's gradient component: the interpolant's where p is inside along the axis, else 0;
// plus off / |p − clamp(p)| where that is positive.
[[gnu::target("avx2"), gnu::always_inline]] inline __m256d clampedGradient(
    __m256d g, const AxisLanes& a, __m256d inv, __m256d outside, __m256d away) {
  const __m256d inner = _mm256_and_pd(a.inside, _mm256_mul_pd(g, inv));
  return _mm256_blendv_pd(inner, _mm256_add_pd(inner, _mm256_div_pd(a.off, outside)), away);
}

// SdfSampler::value with one point per lane, operation for operation: its fast path when all four
// are inside the centre box, else valueClamped's arithmetic for all four (for a lane inside, that
// is the fast path's: c = u, and the outside term is the fast path's "+ 0.0"). Only avx2 is
// enabled here, not fma, so nothing is contracted.
[[gnu::target("avx2"), gnu::always_inline]] inline void sampleFour(
    const SdfSampler& s, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
    const Eigen::Vector3d& p2, const Eigen::Vector3d& p3, SdfSamples& out, size_t k) {
  const __m256d zero = _mm256_setzero_pd(), inv = _mm256_set1_pd(s.inv);
  const __m256d ux =
      voxelCoordinate(_mm256_setr_pd(p0.x(), p1.x(), p2.x(), p3.x()), s.origin[0], s.inv);
  const __m256d uy =
      voxelCoordinate(_mm256_setr_pd(p0.y(), p1.y(), p2.y(), p3.y()), s.origin[1], s.inv);
  const __m256d uz =
      voxelCoordinate(_mm256_setr_pd(p0.z(), p1.z(), p2.z(), p3.z()), s.origin[2], s.inv);
  const __m256d inside =
      _mm256_and_pd(_mm256_and_pd(within(ux, s.hi[0]), within(uy, s.hi[1])), within(uz, s.hi[2]));
  if (_mm256_movemask_pd(inside) == 0xF) {
    const AxisLanes x = insideAxis(ux), y = insideAxis(uy), z = insideAxis(uz);
    const Interpolated r = trilinearLanes(s, x, y, z);
    store(_mm256_add_pd(r.value, zero), _mm256_mul_pd(r.g0, inv), _mm256_mul_pd(r.g1, inv),
          _mm256_mul_pd(r.g2, inv), x, y, z, out, k);
    return;
  }
  const AxisLanes x = clampedAxis(ux, s.resolution, s.hi[0], s.dims[0] - 2);
  const AxisLanes y = clampedAxis(uy, s.resolution, s.hi[1], s.dims[1] - 2);
  const AxisLanes z = clampedAxis(uz, s.resolution, s.hi[2], s.dims[2] - 2);
  const Interpolated r = trilinearLanes(s, x, y, z);
  // The outside term |p − clamp(p)|: 0 inside the box (no square root), NaN for a NaN p; its
  // gradient (p − clamp(p)) / |p − clamp(p)| where it is positive.
  const __m256d off2 =
      _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x.off, x.off), _mm256_mul_pd(y.off, y.off)),
                    _mm256_mul_pd(z.off, z.off));
  const __m256d outside =
      _mm256_blendv_pd(_mm256_sqrt_pd(off2), zero, _mm256_cmp_pd(off2, zero, _CMP_EQ_OQ));
  const __m256d away = _mm256_cmp_pd(outside, zero, _CMP_GT_OQ);
  store(_mm256_add_pd(r.value, outside), clampedGradient(r.g0, x, inv, outside, away),
        clampedGradient(r.g1, y, inv, outside, away), clampedGradient(r.g2, z, inv, outside, away),
        x, y, z, out, k);
}

// Four points per step; a last partial group repeats its last point (out has room, see resize).
[[gnu::target("avx2")]] void sampleFourAtATime(const SdfSampler& s, const Eigen::Vector3d* points,
                                               const int* index, size_t n, SdfSamples& out) {
  for (size_t k = 0; k < n; k += 4) {
    const size_t last = n - 1;
    sampleFour(s, points[index[k]], points[index[std::min(k + 1, last)]],
               points[index[std::min(k + 2, last)]], points[index[std::min(k + 3, last)]], out, k);
  }
}
#endif

}  // namespace

void sampleSdfScalar(const SdfSampler& sampler, const Eigen::Vector3d* points, const int* index,
                     size_t n, SdfSamples* out) {
  out->resize(n);
  for (size_t k = 0; k < n; ++k) sampleOne(sampler, points[index[k]], *out, k);
}

bool sampleSdfAvx2(const SdfSampler& sampler, const Eigen::Vector3d* points, const int* index,
                   size_t n, SdfSamples* out) {
#if defined(__x86_64__)
  if (!cpuHasAvx2()) return false;
  out->resize(n);
  sampleFourAtATime(sampler, points, index, n, *out);
  return true;
#else
  (void)sampler, (void)points, (void)index, (void)n, (void)out;
  return false;
#endif
}

void sampleSdf(const SdfSampler& sampler, const Eigen::Vector3d* points, const int* index, size_t n,
               SdfSamples* out) {
  if (!sampleSdfAvx2(sampler, points, index, n, out))
    sampleSdfScalar(sampler, points, index, n, out);
}

}  // namespace augment
