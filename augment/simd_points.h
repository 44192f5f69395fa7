// Helpers for the AVX2 loops over arrays of Eigen::Vector3d (TransformedPoints::set, the occupancy
// memo test): four x, y, z triples are three 256-bit loads ([x0 y0 z0 x1] [y1 z1 x2 y2]
// [z2 x3 y3 z3]); toLanes regroups them per axis and fromLanes is its inverse (each permute is its
// own inverse). Include only from .cpp files; callers need [[gnu::target("avx2")]].
#pragma once

#if defined(__x86_64__)
#include <immintrin.h>

namespace augment {

// Whether this CPU has AVX2 (asked once).
inline bool cpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

struct FourPoints {
  __m256d x, y, z;  // lane i: point i
};

[[gnu::target("avx2"), gnu::always_inline]] inline FourPoints toLanes(__m256d a, __m256d b,
                                                                      __m256d c) {
  // Blended: x = [x0 x3 x2 x1], y = [y1 y0 y3 y2], z = [z2 z1 z0 z3]; permuted into point order.
  return {
      _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b0100), c, 0b0010), 0b01101100),
      _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b1001), c, 0b0100), 0b10110001),
      _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b0010), c, 0b1001), 0b11000110)};
}

// Stores four points as the triples toLanes read.
[[gnu::target("avx2"), gnu::always_inline]] inline void fromLanes(const FourPoints& p,
                                                                  double* out) {
  const __m256d xp = _mm256_permute4x64_pd(p.x, 0b01101100);
  const __m256d yp = _mm256_permute4x64_pd(p.y, 0b10110001);
  const __m256d zp = _mm256_permute4x64_pd(p.z, 0b11000110);
  _mm256_storeu_pd(out, _mm256_blend_pd(_mm256_blend_pd(xp, yp, 0b0010), zp, 0b0100));
  _mm256_storeu_pd(out + 4, _mm256_blend_pd(_mm256_blend_pd(yp, zp, 0b0010), xp, 0b0100));
  _mm256_storeu_pd(out + 8, _mm256_blend_pd(_mm256_blend_pd(zp, xp, 0b0010), yp, 0b0100));
}

}  // namespace augment
#endif
