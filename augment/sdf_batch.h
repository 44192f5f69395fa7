// SdfSampler::value for many points at once: the occupancy objective's hot loop queries a few
// hundred rope points per evaluation, and doing them four at a time (AVX2, one point per lane)
// takes less time per point (BM_AugmentSdfBatch; docs/benchmarks.md). Every lane does the
// scalar code's operations in its order, in double precision and without fused multiply-adds, so
// each result has the same bits as SdfSampler::value (tests/augment/sdf_batch_test.cpp checks it,
// on both paths): the fast path's when all four points are inside the centre box, else
// valueClamped's (which for a point inside is the fast path's), NaN included.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace augment {

struct SdfSampler;

// One entry per queried point, structure of arrays (the vector path stores whole lanes).
struct SdfSamples {
  std::vector<double> value;
  std::vector<double> gx, gy, gz;  // gradient
  std::vector<int> ix, iy, iz;     // the cell SdfSampler::value reports
  void resize(size_t n);
  Eigen::Vector3d gradient(size_t k) const { return {gx[k], gy[k], gz[k]}; }
  void cell(size_t k, int out[3]) const {
    out[0] = ix[k];
    out[1] = iy[k];
    out[2] = iz[k];
  }
};

// out entry k = sampler.value(points[index[k]], &gradient, cell) for k < n; out is resized to n.
// Picks the AVX2 path when the CPU has AVX2.
void sampleSdf(const SdfSampler& sampler, const Eigen::Vector3d* points, const int* index, size_t n,
               SdfSamples* out);

// The two paths, for tests and benchmarks. sampleSdfAvx2 returns false (and writes nothing) on a
// CPU without AVX2.
void sampleSdfScalar(const SdfSampler& sampler, const Eigen::Vector3d* points, const int* index,
                     size_t n, SdfSamples* out);
bool sampleSdfAvx2(const SdfSampler& sampler, const Eigen::Vector3d* points, const int* index,
                   size_t n, SdfSamples* out);

}  // namespace augment
