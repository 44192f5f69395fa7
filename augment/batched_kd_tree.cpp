#include "augment/batched_kd_tree.h"

#include <flann/flann.hpp>

#include <algorithm>
#include <stdexcept>

namespace augment {

struct BatchedKdTree::Impl {
  // The answers to one kind of query: row i holds the neighbours of point i, nearest first.
  struct Batch {
    bool valid = false;
    double parameter = 0;  // k or the radius
    std::vector<std::vector<size_t>> indices;
    std::vector<std::vector<float>> sqr_distances;
  };

  std::vector<float> coordinates;  // x, y, z of each point, FLANN's row-major matrix
  std::unique_ptr<flann::Index<flann::L2_Simple<float>>> index;
  Batch knn, radius;

  flann::Matrix<float> points() {
    return flann::Matrix<float>(coordinates.data(), coordinates.size() / 3, 3);
  }

  static flann::SearchParams params() {
    flann::SearchParams p(-1, 0.0f, true);  // exact, sorted by distance
    p.cores = 1;
    return p;
  }

  static int copyRow(const std::vector<size_t>& row_indices, const std::vector<float>& row_dists,
                     size_t limit, pcl::Indices& k_indices, std::vector<float>& k_sqr_distances) {
    const size_t n = std::min(row_indices.size(), limit);
    k_indices.resize(n);
    k_sqr_distances.resize(n);
    for (size_t j = 0; j < n; ++j) {
      k_indices[j] = static_cast<pcl::index_t>(row_indices[j]);
      k_sqr_distances[j] = row_dists[j];
    }
    return static_cast<int>(n);
  }
};

BatchedKdTree::BatchedKdTree()
    : pcl::search::Search<pcl::PointXYZ>("BatchedKdTree", true), impl_(new Impl) {}

BatchedKdTree::~BatchedKdTree() = default;

void BatchedKdTree::setInputCloud(const PointCloudConstPtr& cloud, const IndicesConstPtr& indices) {
  if (indices)
    for (size_t i = 0; i < indices->size(); ++i)
      if ((*indices)[i] != static_cast<pcl::index_t>(i) || indices->size() != cloud->size())
        throw std::invalid_argument("BatchedKdTree: a subset of indices is not supported");
  input_ = cloud;
  indices_ = indices;
  impl_->knn = Impl::Batch();
  impl_->radius = Impl::Batch();
  impl_->coordinates.clear();
  impl_->coordinates.reserve(3 * cloud->size());
  for (const pcl::PointXYZ& p : *cloud) {
    impl_->coordinates.push_back(p.x);
    impl_->coordinates.push_back(p.y);
    impl_->coordinates.push_back(p.z);
  }
  impl_->index.reset();
  if (cloud->empty()) return;
  // PCL's k-d tree builds the same index: FLANN's single tree, at most 15 points per leaf.
  impl_->index = std::make_unique<flann::Index<flann::L2_Simple<float>>>(
      impl_->points(), flann::KDTreeSingleIndexParams(15));
  impl_->index->buildIndex();
}

int BatchedKdTree::nearestKSearch(pcl::index_t index, int k, pcl::Indices& k_indices,
                                  std::vector<float>& k_sqr_distances) const {
  Impl::Batch& batch = impl_->knn;
  if (!impl_->index || k <= 0) return 0;
  if (!batch.valid || batch.parameter != k) {
    batch.valid = true;
    batch.parameter = k;
    impl_->index->knnSearch(impl_->points(), batch.indices, batch.sqr_distances,
                            static_cast<size_t>(k), Impl::params());
  }
  return Impl::copyRow(batch.indices[index], batch.sqr_distances[index], static_cast<size_t>(k),
                       k_indices, k_sqr_distances);
}

int BatchedKdTree::radiusSearch(pcl::index_t index, double radius, pcl::Indices& k_indices,
                                std::vector<float>& k_sqr_distances, unsigned int max_nn) const {
  Impl::Batch& batch = impl_->radius;
  if (!impl_->index) return 0;
  if (!batch.valid || batch.parameter != radius) {
    batch.valid = true;
    batch.parameter = radius;
    const float r = static_cast<float>(radius);
    impl_->index->radiusSearch(impl_->points(), batch.indices, batch.sqr_distances, r * r,
                               Impl::params());
  }
  const size_t limit = max_nn == 0 ? batch.indices[index].size() : max_nn;
  return Impl::copyRow(batch.indices[index], batch.sqr_distances[index], limit, k_indices,
                       k_sqr_distances);
}

int BatchedKdTree::nearestKSearch(const pcl::PointXYZ& point, int k, pcl::Indices& k_indices,
                                  std::vector<float>& k_sqr_distances) const {
  if (!impl_->index || k <= 0) return 0;
  float query[3] = {point.x, point.y, point.z};
  std::vector<std::vector<size_t>> indices;
  std::vector<std::vector<float>> dists;
  impl_->index->knnSearch(flann::Matrix<float>(query, 1, 3), indices, dists, static_cast<size_t>(k),
                          Impl::params());
  return Impl::copyRow(indices[0], dists[0], static_cast<size_t>(k), k_indices, k_sqr_distances);
}

int BatchedKdTree::radiusSearch(const pcl::PointXYZ& point, double radius, pcl::Indices& k_indices,
                                std::vector<float>& k_sqr_distances, unsigned int max_nn) const {
  if (!impl_->index) return 0;
  float query[3] = {point.x, point.y, point.z};
  std::vector<std::vector<size_t>> indices;
  std::vector<std::vector<float>> dists;
  const float r = static_cast<float>(radius);
  impl_->index->radiusSearch(flann::Matrix<float>(query, 1, 3), indices, dists, r * r,
                             Impl::params());
  const size_t limit = max_nn == 0 ? indices[0].size() : max_nn;
  return Impl::copyRow(indices[0], dists[0], limit, k_indices, k_sqr_distances);
}

}  // namespace augment
