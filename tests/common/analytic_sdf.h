// Analytic signed distance fields for tests: fills augment::SignedDistanceField (a plain voxel
// grid) from a closed-form distance function, so objective and solver tests run on synthetic
// geometry whose true distances are known, independent of the mesh SDF builder.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "augment/sdf.h"

namespace testing_common {

// Values at voxel centres origin + resolution·(i,j,k) covering [min, max].
template <class F>
augment::SignedDistanceField analyticSdf(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                                         double resolution, F distance) {
  augment::SignedDistanceField sdf;
  sdf.origin = min;
  sdf.resolution = resolution;
  for (int a = 0; a < 3; ++a) {
    sdf.dims[a] = static_cast<int>(std::ceil((max[a] - min[a]) / resolution)) + 1;
  }
  sdf.values.resize(static_cast<size_t>(sdf.dims.prod()));
  for (int k = 0; k < sdf.dims.z(); ++k) {
    for (int j = 0; j < sdf.dims.y(); ++j) {
      for (int i = 0; i < sdf.dims.x(); ++i) {
        const Eigen::Vector3d p = min + resolution * Eigen::Vector3d(i, j, k);
        sdf.values[i + sdf.dims.x() * (j + sdf.dims.y() * k)] = static_cast<float>(distance(p));
      }
    }
  }
  return sdf;
}

// Exact signed distance to an axis-aligned box (negative inside).
inline double boxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& centre,
                          const Eigen::Vector3d& half_size) {
  const Eigen::Vector3d q = (p - centre).cwiseAbs() - half_size;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

// Signed distance to the half space below the plane z = height (negative below).
inline double floorDistance(const Eigen::Vector3d& p, double height) {
  return p.z() - height;
}

}  // namespace testing_common
