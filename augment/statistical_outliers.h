// Statistical outlier removal (Rusu et al. 2008), as PCL's StatisticalOutlierRemoval computes it,
// over BatchedKdTree: for each point the mean distance d_i to its k nearest neighbours (itself
// excluded); with μ and σ the mean and the sample standard deviation of the d_i, the points with
// d_i > μ + stddev_mul · σ are dropped. Same arithmetic, same order, so the same points as PCL's
// filter keeps (tests/augment/batched_kd_tree_test.cpp holds it to that); PCL's filter cannot
// be given another search, and its own k-d tree costs a system call per point.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace augment {

// The inliers of `cloud`, in their input order. Points with a non-finite coordinate are kept
// with d_i = 0 as PCL keeps them; a cloud of k points or fewer is returned whole.
pcl::PointCloud<pcl::PointXYZ> statisticalInliers(
    const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, int k, double stddev_mul);

}  // namespace augment
