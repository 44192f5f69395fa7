// libaugscope_cloud.so: PCL's voxel grid and Euclidean clustering (augment/cloud_module.h).
#include <pcl/filters/voxel_grid.h>
#include <pcl/segmentation/extract_clusters.h>

#include <limits>
#include <type_traits>

#include "augment/cloud_module.h"

extern "C" void augscope_voxel_grid_filter(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                                           float leaf, pcl::PointCloud<pcl::PointXYZ>& out) {
  static_assert(std::is_same_v<decltype(augscope_voxel_grid_filter), augment::VoxelGridFilter>);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(cloud);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(out);
}

extern "C" void augscope_euclidean_clusters(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                                            const pcl::search::Search<pcl::PointXYZ>::Ptr& search,
                                            double tolerance, int min_points,
                                            std::vector<pcl::PointIndices>& clusters) {
  static_assert(std::is_same_v<decltype(augscope_euclidean_clusters), augment::EuclideanClusters>);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(tolerance);
  extraction.setMinClusterSize(min_points);
  extraction.setMaxClusterSize(std::numeric_limits<int>::max());
  extraction.setSearchMethod(search);
  extraction.setInputCloud(cloud);
  extraction.extract(clusters);
}
