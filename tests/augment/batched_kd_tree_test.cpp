// The cloud filter's own search (augment/batched_kd_tree.h) and outlier statistic
// (augment/statistical_outliers.h) against PCL's: PCL's k-d tree, statistical outlier removal and
// Euclidean clustering on the same clouds are the oracle. The clouds are the synthetic depth-camera
// clouds of the bundled recordings' ropes after the filter's voxel grid, with 5% and 30% outliers.
#include <gtest/gtest.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "augment/batched_kd_tree.h"
#include "augment/example.h"
#include "augment/seeds.h"
#include "augment/statistical_outliers.h"
#include "augment/synthetic_cloud.h"
#include "common/bundled_bay.h"

namespace {

namespace fs = std::filesystem;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// Every bundled state's synthetic cloud, voxelized at the filter's 6 mm, for two outlier shares.
std::vector<Cloud::Ptr> voxelizedClouds() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(testing_common::sourceDir() / "assets/examples"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<Cloud::Ptr> out;
  for (const double outliers : {0.05, 0.30})
    for (const fs::path& file : files) {
      const augment::Example ex = augment::loadExample(file, 25);
      for (size_t k = 0; k < ex.states.size(); ++k) {
        augment::SyntheticCloudOptions o;
        o.outlier_share = outliers;
        const augment::Points points = augment::syntheticRopeCloud(
            ex.states[k].rope, 0.01, o, augment::splitmix64(k ^ augment::fnv1a64(ex.name)));
        Cloud::Ptr raw(new Cloud);
        for (const Eigen::Vector3d& p : points)
          raw->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                       static_cast<float>(p.z())));
        Cloud::Ptr voxels(new Cloud);
        pcl::VoxelGrid<pcl::PointXYZ> grid;
        grid.setInputCloud(raw);
        grid.setLeafSize(0.006f, 0.006f, 0.006f);
        grid.filter(*voxels);
        out.push_back(voxels);
      }
    }
  return out;
}

bool samePoints(const Cloud& a, const Cloud& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].z != b[i].z) return false;
  return true;
}

TEST(BatchedKdTree, FindsTheNeighboursPclsKdTreeFinds) {
  const std::vector<Cloud::Ptr> clouds = voxelizedClouds();
  ASSERT_EQ(clouds.size(), 68u);  // 34 states, two outlier shares
  long queries = 0;
  for (const Cloud::Ptr& cloud : clouds) {
    augment::BatchedKdTree batched;
    batched.setInputCloud(cloud);
    pcl::search::KdTree<pcl::PointXYZ> pcl_tree(true);
    pcl_tree.setInputCloud(cloud);
    pcl::Indices a, b;
    std::vector<float> da, db;
    for (int i = 0; i < static_cast<int>(cloud->size()); ++i) {
      batched.nearestKSearch(i, 9, a, da);
      pcl_tree.nearestKSearch(i, 9, b, db);
      ASSERT_EQ(da, db) << "9 nearest of point " << i;
      EXPECT_EQ(a.front(), i);
      batched.radiusSearch(i, 0.012, a, da);
      pcl_tree.radiusSearch(i, 0.012, b, db);
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      ASSERT_EQ(a, b) << "within 12 mm of point " << i;
      queries += 2;
    }
    // Queries by point (not served from the batch) give the same as by index.
    batched.nearestKSearch((*cloud)[0], 9, a, da);
    pcl_tree.nearestKSearch((*cloud)[0], 9, b, db);
    EXPECT_EQ(da, db);
  }
  EXPECT_GT(queries, 50000);
}

TEST(StatisticalOutliers, KeepsExactlyThePointsPclsFilterKeeps) {
  const std::vector<Cloud::Ptr> clouds = voxelizedClouds();
  ASSERT_EQ(clouds.size(), 68u);
  size_t removed = 0;
  for (const Cloud::Ptr& cloud : clouds) {
    Cloud expected;
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(cloud);
    sor.setMeanK(8);
    sor.setStddevMulThresh(2.0);
    sor.filter(expected);
    const Cloud kept = augment::statisticalInliers(cloud, 8, 2.0);
    ASSERT_TRUE(samePoints(kept, expected))
        << kept.size() << " kept against PCL's " << expected.size();
    removed += cloud->size() - kept.size();
  }
  // Not a vacuous equality: the filter removes points from these clouds.
  EXPECT_GT(removed, 500u);
  std::printf("68 clouds: %zu points removed, the same as PCL's filter\n", removed);
}

TEST(BatchedKdTree, ClustersAsPclsKdTreeClusters) {
  const std::vector<Cloud::Ptr> clouds = voxelizedClouds();
  ASSERT_EQ(clouds.size(), 68u);
  size_t clusters = 0;
  for (const Cloud::Ptr& cloud : clouds) {
    std::vector<pcl::PointIndices> expected, got;
    for (const bool batched : {false, true}) {
      pcl::search::Search<pcl::PointXYZ>::Ptr tree;
      if (batched)
        tree.reset(new augment::BatchedKdTree);
      else
        tree.reset(new pcl::search::KdTree<pcl::PointXYZ>);
      tree->setInputCloud(cloud);
      pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
      extraction.setClusterTolerance(0.012);
      extraction.setMinClusterSize(12);
      extraction.setSearchMethod(tree);
      extraction.setInputCloud(cloud);
      extraction.extract(batched ? got : expected);
    }
    ASSERT_EQ(got.size(), expected.size());
    for (size_t c = 0; c < got.size(); ++c) EXPECT_EQ(got[c].indices, expected[c].indices);
    clusters += got.size();
  }
  EXPECT_GE(clusters, 68u);
}

}  // namespace
