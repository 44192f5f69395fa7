// The method on the bundled recordings (scenes/engine_bay.json, assets/examples/*.json), checked
// independently of the solver's own bookkeeping: accepted augmentations keep occupancy (no point
// newly inside) and grasps (tool links by forward kinematics within the IK tolerance of the held
// rope points), are rigid motions of the original, the draped recording's ones still touch the
// engine, and the free-space ones are diverse.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include "augment/example.h"
#include "augment/robot.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "augment/seeds.h"
#include "augment/solver.h"
#include "common/bundled_bay.h"
#include "common/run_command.h"

namespace augment {
namespace {

namespace fs = std::filesystem;

using Bay = testing_common::BundledBay;
using testing_common::bundledBay;
using testing_common::bundledRecording;

std::vector<AugmentationResult> augment(const AugmentationProblem& p, int n, std::uint64_t seed) {
  AugmentSettings s;
  s.count = n;
  s.seed = seed;
  s.trace = false;
  return augmentExample(p, s);
}

// Distance from p to the named environment mesh (exact, over its triangles).
double meshDistance(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    best = std::min(best, pointTriangleDistanceSquared(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                       mesh.vertices[t[2]]));
  }
  return std::sqrt(best);
}

class BundledAugmentTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledAugmentTest, AcceptedAugmentationsKeepOccupancyGraspsAndShape) {
  const Bay& b = bundledBay();
  const Example original = bundledRecording(GetParam());
  const AugmentationProblem p(b.scene, b.sdf, &*b.robot, original);
  const double theta = b.scene.rope.radius + b.scene.occupancy.contact_margin;
  const double tol = b.scene.occupancy.penetration_tolerance;
  const std::vector<std::string> robot_joints = b.robot->jointNames();
  int accepted = 0;
  for (const AugmentationResult& r : augment(p, 12, 11)) {
    if (!r.accepted()) continue;
    ++accepted;
    const Example& a = r.augmented;
    // Occupancy, recomputed from the recordings: densify both and compare O(p) with O(p̃).
    const MovedPoints before = collectMovedPoints(original, b.scene.occupancy.points_per_segment);
    const MovedPoints after = collectMovedPoints(a, b.scene.occupancy.points_per_segment);
    int flips = 0, newly_inside = 0;
    for (const int i : before.dense) {
      const double d0 = b.sdf.value(before.points[i]), d = b.sdf.value(after.points[i]);
      flips += (d0 < theta) != (d < theta);
      newly_inside += d < -tol && d0 >= -tol;
    }
    EXPECT_LE(flips, b.scene.acceptance.max_occupancy_flips) << r.describe(original.name);
    EXPECT_EQ(newly_inside, 0) << r.describe(original.name);
    // Grasps: forward kinematics of the augmented joints puts each tool at its held rope point.
    for (const State& s : a.states) {
      std::vector<double> joints(robot_joints.size());
      for (size_t j = 0; j < robot_joints.size(); ++j) {
        const auto it = std::find(a.joint_names.begin(), a.joint_names.end(), robot_joints[j]);
        ASSERT_NE(it, a.joint_names.end());
        joints[j] = s.joints[it - a.joint_names.begin()];
      }
      EXPECT_TRUE(b.robot->withinLimits(joints));
      const auto tools = b.robot->toolPositions(joints);
      for (int k = 0; k < 2; ++k) {
        EXPECT_LT((tools[k] - s.rope[b.scene.robot.grippers[k].rope_index]).norm(),
                  b.scene.acceptance.max_ik_error)
            << r.describe(original.name);
      }
    }
    // Rigid: pairwise rope distances of every state preserved to 1e-9 relative.
    double worst = 0;
    for (size_t s = 0; s < a.states.size(); ++s) {
      const Points& p0 = original.states[s].rope;
      const Points& p1 = a.states[s].rope;
      for (size_t i = 0; i < p0.size(); ++i) {
        for (size_t j = i + 1; j < p0.size(); ++j) {
          const double d0 = (p0[i] - p0[j]).norm();
          worst = std::max(worst, std::abs((p1[i] - p1[j]).norm() - d0) / d0);
        }
      }
    }
    EXPECT_LT(worst, 1e-9);
  }
  RecordProperty("accepted", accepted);
  // Draped, hanging and on-platform recordings yield accepted augmentations out of 12 draws. The
  // snagged and tunnel recordings often do not: almost any rigid motion of a rope hooked around a
  // part loses or gains more than 8 contacts (a known limit of one rigid transform, rejected
  // honestly rather than replaced by the original).
  const bool hard = GetParam().rfind("snagged", 0) == 0 || GetParam() == "under_engine_pull";
  if (!hard) {
    EXPECT_GE(accepted, 1) << GetParam();
  }
}

INSTANTIATE_TEST_SUITE_P(EveryRecording, BundledAugmentTest,
                         ::testing::Values("draped_engine", "draped_engine_seed7",
                                           "hanging_above_engine", "hanging_free", "on_platform",
                                           "on_platform_push", "snagged_pulley", "snagged_tank",
                                           "under_engine_pull"));

TEST(BundledAugment, DrapedOverTheEngineStaysOnTheEngine) {
  const Bay& b = bundledBay();
  const Example original = bundledRecording("draped_engine");
  const AugmentationProblem p(b.scene, b.sdf, &*b.robot, original);
  const auto engine = std::find_if(b.scene.environment.begin(), b.scene.environment.end(),
                                   [](const EnvironmentMesh& m) { return m.name == "engine"; });
  ASSERT_NE(engine, b.scene.environment.end());
  // θ plus one voxel: the SDF that decides contact is interpolated on a 1 cm grid.
  const double touching =
      b.scene.rope.radius + b.scene.occupancy.contact_margin + b.scene.sdf.resolution;
  int accepted = 0;
  for (const AugmentationResult& r : augment(p, 20, 3)) {
    if (!r.accepted()) continue;
    ++accepted;
    for (size_t s = 0; s < original.states.size(); ++s) {
      int on_engine = 0;
      for (const Eigen::Vector3d& q : r.augmented.states[s].rope) {
        on_engine += meshDistance(engine->mesh, q) < touching;
      }
      EXPECT_GE(on_engine, 3) << "state " << s << ": " << r.describe(original.name);
    }
  }
  EXPECT_GE(accepted, 3) << "of 20";
}

TEST(BundledAugment, FreeSpaceAugmentationsAreDiverse) {
  const Bay& b = bundledBay();
  const AugmentationProblem p(b.scene, b.sdf, &*b.robot, bundledRecording("hanging_free"));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  int accepted = 0;
  for (const AugmentationResult& r : augment(p, 30, 4)) {
    if (!r.accepted()) continue;
    ++accepted;
    lo = lo.cwiseMin(r.final.t);
    hi = hi.cwiseMax(r.final.t);
  }
  ASSERT_GE(accepted, 15) << "of 30";
  const Eigen::Vector3d range =
      b.scene.transform_bounds.translation_max - b.scene.transform_bounds.translation_min;
  // Horizontal translations are free in free space: the accepted ones span most of [T−, T+]
  // (y a little less: the hands, 10 cm in front of the front panel, keep their clearance to it).
  for (int a = 0; a < 2; ++a) {
    EXPECT_GT((hi[a] - lo[a]) / range[a], 0.5) << "axis " << a << " spread " << hi[a] - lo[a];
  }
}

}  // namespace
}  // namespace augment
