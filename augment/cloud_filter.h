// Cloud filter: the first half of fitting a rope to a depth camera's cloud (rope_fit.h has the
// second). It turns a raw, unordered cloud of one state into the points that belong to the rope,
// with PCL, in this order:
// 1. a voxel grid (one centroid per occupied voxel of `voxel` metres), so that the density no
//    longer depends on the camera's distance and the later steps cost the same for any cloud;
// 2. exclusion: points the caller's predicate calls inside the environment or a gripper link;
// 3. statistical outlier removal (statistical_outliers.h, PCL's statistic): a point whose mean
//    distance to its k nearest neighbours is more than `outlier_stddev` standard deviations above
//    the cloud's mean of that distance is dropped;
// 4. PCL's Euclidean clustering on a k-d tree (batched_kd_tree.h; points closer than
//    `cluster_tolerance` join a cluster):
//    clusters of fewer than `min_cluster_points` points are dropped. Occlusion gaps split the rope
//    into several clusters, so all large clusters are kept; the cloud is rejected when none spans
//    `min_rope_span` (the diagonal of its bounding box, metres).
// All steps are deterministic (no random sampling); coordinates are world-frame metres.
#pragma once

#include <functional>
#include <string>

#include "augment/example.h"

namespace augment {

struct CloudFilterOptions {
  double voxel = 0.006;
  int outlier_neighbors = 8;
  double outlier_stddev = 2.0;
  double cluster_tolerance = 0.012;
  int min_cluster_points = 12;
  double min_rope_span = 0.08;
};

struct FilteredCloud {
  Points points;  // the rope's points, cluster by cluster
  int raw = 0, after_voxel = 0, after_exclusion = 0, after_outliers = 0;
  int clusters = 0;         // clusters kept
  double largest_span = 0;  // bounding-box diagonal of the largest cluster
  std::string error;        // empty: a rope was found; else why not (one phrase)
};

// `excluded` (may be empty) says whether a point lies inside the environment or a gripper link.
FilteredCloud filterRopeCloud(const Points& cloud, const CloudFilterOptions& options,
                              const std::function<bool(const Eigen::Vector3d&)>& excluded);

}  // namespace augment
