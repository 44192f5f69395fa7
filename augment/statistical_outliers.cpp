#include "augment/statistical_outliers.h"

#include <cmath>
#include <vector>

#include "augment/batched_kd_tree.h"

namespace augment {

pcl::PointCloud<pcl::PointXYZ> statisticalInliers(
    const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, int k, double stddev_mul) {
  const int n = static_cast<int>(cloud->size());
  if (n <= k || k <= 0) return *cloud;
  BatchedKdTree tree;
  tree.setInputCloud(cloud);
  const int searcher_k = k + 1;  // the first neighbour is the point itself
  pcl::Indices nn_indices;
  std::vector<float> nn_dists;
  std::vector<float> distances(n, 0.0f);
  int valid = 0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite((*cloud)[i].x) || !std::isfinite((*cloud)[i].y) ||
        !std::isfinite((*cloud)[i].z))
      continue;
    if (tree.nearestKSearch(i, searcher_k, nn_indices, nn_dists) == 0) continue;
    double sum = 0.0;
    for (int j = 1; j < searcher_k; ++j) sum += std::sqrt(nn_dists[j]);
    distances[i] = static_cast<float>(sum / k);
    ++valid;
  }
  // Accumulated as PCL does: the square in float, the sums in double.
  double sum = 0, sq_sum = 0;
  for (const float d : distances) {
    sum += d;
    sq_sum += d * d;
  }
  const double mean = sum / static_cast<double>(valid);
  const double variance =
      (sq_sum - sum * sum / static_cast<double>(valid)) / (static_cast<double>(valid) - 1);
  const double threshold = mean + stddev_mul * std::sqrt(variance);
  pcl::PointCloud<pcl::PointXYZ> inliers;
  inliers.reserve(n);
  for (int i = 0; i < n; ++i)
    if (!(distances[i] > threshold)) inliers.push_back((*cloud)[i]);
  return inliers;
}

}  // namespace augment
