#include "augment/cloud_filter.h"

#include <pcl/console/print.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>

#include "augment/batched_kd_tree.h"
#include "augment/cloud_module.h"
#include "augment/statistical_outliers.h"
#include "augment/text_format.h"
#include "core/module_loader.h"

namespace augment {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// Coordinates beyond this (metres) are no scene of ours; PCL's float voxel indices and squared
// distances would overflow on them.
constexpr double kMaxCoordinate = 1e3;

}  // namespace

FilteredCloud filterRopeCloud(const Points& cloud, const CloudFilterOptions& options,
                              const std::function<bool(const Eigen::Vector3d&)>& excluded) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  FilteredCloud out;
  out.raw = static_cast<int>(cloud.size());
  if (cloud.empty()) {
    out.error = "the cloud is empty";
    return out;
  }
  Cloud::Ptr raw(new Cloud);
  raw->reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud[i];
    if (!p.allFinite()) {
      out.error = "point " + std::to_string(i) + " has a non-finite coordinate";
      return out;
    }
    if (p.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      out.error = "point " + std::to_string(i) + " is more than 1 km from the origin";
      return out;
    }
    raw->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                 static_cast<float>(p.z())));
  }

  static VoxelGridFilter* const voxel_grid =
      core::moduleFunction<VoxelGridFilter>(kCloudModule, kVoxelGridFilter);
  static EuclideanClusters* const euclidean_clusters =
      core::moduleFunction<EuclideanClusters>(kCloudModule, kEuclideanClusters);
  Cloud::Ptr voxels(new Cloud);
  voxel_grid(raw, static_cast<float>(options.voxel), *voxels);
  out.after_voxel = static_cast<int>(voxels->size());

  Cloud::Ptr kept(new Cloud);
  kept->reserve(voxels->size());
  for (const pcl::PointXYZ& p : *voxels)
    if (!excluded || !excluded(p.getVector3fMap().cast<double>())) kept->push_back(p);
  out.after_exclusion = static_cast<int>(kept->size());

  Cloud::Ptr inliers(new Cloud);
  if (static_cast<int>(kept->size()) > options.outlier_neighbors) {
    *inliers = statisticalInliers(kept, options.outlier_neighbors, options.outlier_stddev);
  } else {
    *inliers = *kept;
  }
  out.after_outliers = static_cast<int>(inliers->size());
  if (inliers->empty()) {
    out.error = "no points are left outside the environment and the grippers";
    return out;
  }

  const BatchedKdTree::Ptr tree(new BatchedKdTree);
  tree->setInputCloud(inliers);
  std::vector<pcl::PointIndices> clusters;
  euclidean_clusters(inliers, tree, options.cluster_tolerance, options.min_cluster_points,
                     clusters);
  for (const pcl::PointIndices& cluster : clusters) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
    for (const int i : cluster.indices) {
      const Eigen::Vector3d p = (*inliers)[i].getVector3fMap().cast<double>();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      out.points.push_back(p);
    }
    out.largest_span = std::max(out.largest_span, (hi - lo).norm());
    ++out.clusters;
  }
  if (out.largest_span < options.min_rope_span) {
    out.error = "no rope-sized cluster (the largest of " + std::to_string(out.clusters) +
                " spans " + format("%.3f m", out.largest_span) + ", expected at least " +
                format("%.3f m", options.min_rope_span) + ")";
  }
  return out;
}

}  // namespace augment
