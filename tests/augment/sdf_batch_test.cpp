// sampleSdf (four points per AVX2 step) must give SdfSampler::value's bits for every point: value,
// gradient and cell, inside the centre box, on and beyond its faces, and for NaN, so that using it
// in the occupancy objective changed no result of the solver.
#include "augment/sdf_batch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "augment/sdf.h"
#include "common/analytic_sdf.h"

namespace {

using augment::SdfSampler;
using augment::SdfSamples;
using Eigen::Vector3d;

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

augment::SignedDistanceField boxSdf() {
  return testing_common::analyticSdf(
      Vector3d(-0.3, -0.2, -0.25), Vector3d(0.3, 0.25, 0.2), 0.02, [](const Vector3d& p) {
        return testing_common::boxDistance(p, Vector3d(0.02, 0.01, -0.03),
                                           Vector3d(0.1, 0.12, 0.08));
      });
}

// Mostly inside the centre box, a fifth beyond its faces, some exactly on a face or a voxel centre
// (u == 0, u == dims − 1, integral u), and a few NaN coordinates.
std::vector<Vector3d> testPoints(const augment::SignedDistanceField& sdf, int n) {
  std::mt19937_64 rng(7);
  const Vector3d hi = sdf.origin + sdf.resolution * (sdf.dims.cast<double>() - Vector3d::Ones());
  std::vector<Vector3d> points;
  for (int k = 0; k < n; ++k) {
    Vector3d p;
    for (int a = 0; a < 3; ++a) {
      const double margin = 0.03;
      p[a] = std::uniform_real_distribution<double>(sdf.origin[a] - margin, hi[a] + margin)(rng);
    }
    switch (k % 23) {
      case 3:
        p.x() = sdf.origin.x();
        break;
      case 5:
        p.y() = hi.y();
        break;
      case 7:
        p.z() = sdf.origin.z() + 4 * sdf.resolution;
        break;
      case 11:
        p = sdf.origin;
        break;
      case 13:
        p[k % 3] = std::numeric_limits<double>::quiet_NaN();
        break;
      default:
        break;
    }
    points.push_back(p);
  }
  return points;
}

void expectSameAsOneAtATime(const SdfSampler& sampler, const std::vector<Vector3d>& points,
                            const std::vector<int>& index, const SdfSamples& samples) {
  for (size_t k = 0; k < index.size(); ++k) {
    const Vector3d& p = points[index[k]];
    Vector3d g;
    int cell[3];
    const double d = sampler.value(p, &g, cell);
    ASSERT_TRUE(sameBits(d, samples.value[k])) << k << ": " << p.transpose();
    const Vector3d batch_g = samples.gradient(k);
    for (int a = 0; a < 3; ++a)
      ASSERT_TRUE(sameBits(g[a], batch_g[a])) << k << ": " << p.transpose();
    int batch_cell[3];
    samples.cell(k, batch_cell);
    for (int a = 0; a < 3; ++a) ASSERT_EQ(cell[a], batch_cell[a]) << k << ": " << p.transpose();
  }
}

TEST(SdfBatch, BothPathsGiveOneAtATimesBits) {
  const augment::SignedDistanceField sdf = boxSdf();
  const SdfSampler sampler(sdf);
  const std::vector<Vector3d> points = testPoints(sdf, 20000);
  int outside = 0, nan = 0;
  for (const Vector3d& p : points) {
    const Vector3d u = (p - sdf.origin) / sdf.resolution;
    nan += p.hasNaN();
    outside += !p.hasNaN() &&
               !((u.array() > 0).all() && (u.array() < sdf.dims.cast<double>().array() - 1).all());
  }
  ASSERT_GT(outside, 2000);  // the general path is exercised, in mixed groups of four
  ASSERT_GT(nan, 500);
  // Every point, then an every-third subset (the objective samples its pending points by index);
  // both leave a partial last group of four.
  std::vector<int> all(points.size() - 1);
  std::iota(all.begin(), all.end(), 0);
  std::vector<int> some;
  for (int i = 2; i < static_cast<int>(points.size()); i += 3) some.push_back(i);
  for (const std::vector<int>* index : {&all, &some}) {
    SCOPED_TRACE(index->size());
    ASSERT_NE(index->size() % 4, 0u);
    SdfSamples scalar;
    augment::sampleSdfScalar(sampler, points.data(), index->data(), index->size(), &scalar);
    expectSameAsOneAtATime(sampler, points, *index, scalar);
    SdfSamples dispatched;
    augment::sampleSdf(sampler, points.data(), index->data(), index->size(), &dispatched);
    expectSameAsOneAtATime(sampler, points, *index, dispatched);
    SdfSamples avx2;
    if (augment::sampleSdfAvx2(sampler, points.data(), index->data(), index->size(), &avx2)) {
      expectSameAsOneAtATime(sampler, points, *index, avx2);
    } else {
      GTEST_LOG_(INFO) << "this CPU has no AVX2: only the scalar path was checked";
    }
  }
}

TEST(SdfBatch, FewerPointsThanALane) {
  const augment::SignedDistanceField sdf = boxSdf();
  const SdfSampler sampler(sdf);
  const std::vector<Vector3d> points = testPoints(sdf, 3);
  for (size_t n = 0; n <= points.size(); ++n) {
    std::vector<int> index(n);
    std::iota(index.begin(), index.end(), 0);
    SdfSamples samples;
    augment::sampleSdf(sampler, points.data(), index.data(), n, &samples);
    expectSameAsOneAtATime(sampler, points, index, samples);
  }
}

}  // namespace
