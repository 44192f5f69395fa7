// Synthetic rope cloud: what a depth camera would see of a known rope, for tests, benchmarks and
// demos of `augscope fit-rope`. The rope is the tube of `radius` about the polyline through the
// rope's points; surface points are drawn uniformly by arc length and angle about the axis (a
// frame normal to each segment), with isotropic Gaussian noise of `noise` metres per coordinate.
// `gaps` occluded spans of arc length uniform in [max_gap / 2, max_gap], anywhere along the rope,
// get no points. A share `outlier_share` of the cloud's points are outliers, uniform in the rope's
// bounding box grown by `outlier_margin`. The points come in a random order. All draws come from
// one Rng(seed) (seeds.h), so a seed gives the same cloud on every platform.
#pragma once

#include <cstdint>

#include "augment/example.h"

namespace augment {

struct SyntheticCloudOptions {
  int points = 2000;  // total, outliers included
  double noise = 0.002;
  double outlier_share = 0.05;
  int gaps = 2;
  double max_gap = 0.08;
  double outlier_margin = 0.1;
};

Points syntheticRopeCloud(const Points& rope, double radius, const SyntheticCloudOptions& options,
                          std::uint64_t seed);

// A raw recording (raw_recording.h) of a true one: state k's cloud is syntheticRopeCloud of its
// rope with seed splitmix64(splitmix64(seed ^ fnv1a64(name)) ^ k), written as
// out_dir/NAME_state_KKK.pcd beside out_dir/NAME.json, whose scene path is rewritten relative to
// out_dir. `example_file` is where the true recording was read from (for its scene path). Returns
// the raw recording's path.
std::filesystem::path writeSyntheticRawRecording(const Example& example,
                                                 const std::filesystem::path& example_file,
                                                 const std::filesystem::path& out_dir,
                                                 double radius,
                                                 const SyntheticCloudOptions& options,
                                                 std::uint64_t seed);

// Writes points as an ASCII PCD file (fields x y z, float) through a temporary file and rename.
void writePcdPoints(const Points& points, const std::filesystem::path& path);

}  // namespace augment
