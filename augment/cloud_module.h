// The cloud module's interface (augment/modules/cloud_module.cpp, libaugscope_cloud.so): PCL's
// voxel grid and Euclidean clustering, the two steps of cloud_filter.h whose libraries
// (pcl_filters, and pcl_segmentation with pcl_features) would otherwise cost every process about
// 0.1 s of symbol relocation at start (docs/benchmarks.md).
#pragma once

#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include <vector>

namespace augment {

// pcl::VoxelGrid: one centroid per occupied cube of side `leaf` metres.
using VoxelGridFilter = void(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, float leaf,
                             pcl::PointCloud<pcl::PointXYZ>& out);
// pcl::EuclideanClusterExtraction over `search` (already given `cloud`): the clusters of at least
// `min_points` points whose members are closer than `tolerance` metres to one another.
using EuclideanClusters = void(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                               const pcl::search::Search<pcl::PointXYZ>::Ptr& search,
                               double tolerance, int min_points,
                               std::vector<pcl::PointIndices>& clusters);

inline constexpr const char* kCloudModule = "augscope_cloud";
inline constexpr const char* kVoxelGridFilter = "augscope_voxel_grid_filter";
inline constexpr const char* kEuclideanClusters = "augscope_euclidean_clusters";

}  // namespace augment
