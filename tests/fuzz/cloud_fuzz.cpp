// Fuzzes fit-rope's cloud path: a PCD file read by the guarded reader (augment::readPcdPoints),
// then filtered (augment::filterRopeCloud) and fitted (augment::fitRope) between two fixed
// grippers, with the first fit as the prior of a second, over an analytic box on a floor (so the
// fit's push-out and the settling of hidden points run too). The oracle: the reader throws
// core::InputError or returns points, the filter and the fit return a result or an error phrase,
// and a fit without an error has the rope's point count and finite points. Seeds:
// tests/fuzz/corpus/cloud/ (ropes hanging between the grippers below, with gaps and outliers).
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "augment/cloud_filter.h"
#include "augment/pcd_reader.h"
#include "augment/rope_fit.h"
#include "core/input_error.h"
#include "fuzz_input.h"
#include "tests/common/analytic_sdf.h"

namespace {

// A 0.2 × 0.2 × 0.25 m box on the floor z = 0, under the middle of the seeds' ropes.
const augment::SignedDistanceField& boxOnFloor() {
  static const augment::SignedDistanceField sdf = testing_common::analyticSdf(
      {-0.6, 0.1, -0.1}, {0.6, 0.9, 0.8}, 0.02, [](const Eigen::Vector3d& p) {
        return std::min(testing_common::boxDistance(p, {0, 0.5, 0.125}, {0.1, 0.1, 0.125}), p.z());
      });
  return sdf;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fuzz::writeInput(data, size, "fuzz_cloud.pcd");
  augment::Points cloud;
  try {
    cloud = augment::readPcdPoints(path, -1);
  } catch (const core::InputError&) {
    return 0;
  }
  const augment::FilteredCloud filtered = augment::filterRopeCloud(cloud, {}, {});
  if (!filtered.error.empty()) return 0;
  augment::RopeFitInput in;
  in.cloud = &filtered.points;
  in.grippers = {Eigen::Vector3d(-0.3, 0.5, 0.4), Eigen::Vector3d(0.3, 0.5, 0.4)};
  in.environment = &boxOnFloor();
  const augment::RopeFit first = augment::fitRope(in);
  if (!first.error.empty()) return 0;
  in.prior = &first.rope;
  const augment::RopeFit second = augment::fitRope(in);
  for (const augment::RopeFit* fit : {&first, &second}) {
    if (!fit->error.empty()) continue;
    if (static_cast<int>(fit->rope.size()) != in.points) std::abort();
    for (const Eigen::Vector3d& p : fit->rope)
      if (!p.allFinite()) std::abort();
  }
  return 0;
}
