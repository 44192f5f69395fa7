// A k-d tree for PCL's filters that answers their per-point queries from one batched search.
// PCL's filters (statistical outlier removal, Euclidean clustering) ask their search for the
// neighbours of every input point, one point at a time. PCL's own k-d tree hands each query to
// FLANN, which opens an OpenMP parallel region per query (one thread, but a futex system call at
// its end each time). This search instead answers the first query of a kind (k nearest for one k,
// or within one radius) for all points of the input cloud in one FLANN call, keeps the answers,
// and serves the later queries of that kind from them.
//
// Results are exact (FLANN's single k-d tree, unlimited checks, no epsilon), sorted by squared
// distance, so the query point itself comes first, as PCL's k-d tree gives them. A query by point
// rather than by index searches FLANN directly. Not safe to share between threads.
#pragma once

#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include <memory>
#include <vector>

namespace augment {

class BatchedKdTree : public pcl::search::Search<pcl::PointXYZ> {
 public:
  using Ptr = std::shared_ptr<BatchedKdTree>;
  BatchedKdTree();
  ~BatchedKdTree() override;

  // Only all the cloud's indices in order (as PCL's clustering passes them): it throws otherwise.
  void setInputCloud(const PointCloudConstPtr& cloud,
                     const IndicesConstPtr& indices = IndicesConstPtr()) override;

  int nearestKSearch(pcl::index_t index, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override;
  int radiusSearch(pcl::index_t index, double radius, pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances, unsigned int max_nn = 0) const override;

  int nearestKSearch(const pcl::PointXYZ& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override;
  int radiusSearch(const pcl::PointXYZ& point, double radius, pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances, unsigned int max_nn = 0) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace augment
