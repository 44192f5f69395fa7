// What "accepted" promises, checked on every accepted augmentation of every bundled recording over
// several seeds, and of every recording of a generated scene (augscope generate-scene, a bay the
// method was not tuned on), each property by a method other than the one the product decides it
// with:
// - rigid: every pairwise distance of rope points (all states), grippers and actions is kept,
//   from raw coordinates;
// - no new tube penetration: the exact oracle (common/exact_geometry.h: brute-force distances and
//   winding numbers, no FCL, no SDF) measures each rope segment's tube depth, which may exceed
//   the original's (or 0) by at most the scene's tolerance plus both sides' sampling bounds;
// - the robot clear of the environment: its link surfaces sampled every 1 cm
//   (common/robot_surface.h) at the augmented joints, none deeper than 1 mm in the oracle;
// - re-simulation within the limit the run used (max_resim_error or the original's floor);
// - the grippers hold the rope ends: forward kinematics of the augmented joints puts each tool
//   within max_ik_error of its held rope point, and the recorded gripper positions are those
//   points.
// The set must not be empty: each scene has its minimum count of accepted augmentations.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "augment/environment_geometry.h"
#include "augment/evaluation.h"
#include "augment/robot_collision.h"
#include "augment/rope_sim.h"
#include "augment/solver.h"
#include "common/exact_geometry.h"
#include "common/robot_surface.h"
#include "common/run_command.h"
#include "common/test_scale.h"

namespace augment {
namespace {

namespace fs = std::filesystem;
using testing_common::ExactEnvironment;
using testing_common::RobotSurfaceSampler;

constexpr double kOracleSpacing = 2.5e-4;  // tube samples of the oracle (its error: half of it)

std::vector<Eigen::Vector3d> allPoints(const Example& e) {
  std::vector<Eigen::Vector3d> points;
  for (const State& s : e.states) {
    points.insert(points.end(), s.rope.begin(), s.rope.end());
    points.insert(points.end(), s.grippers.begin(), s.grippers.end());
  }
  for (const Action& a : e.actions)
    points.insert(points.end(), a.grippers.begin(), a.grippers.end());
  return points;
}

double maxDistanceChange(const Example& a, const Example& b) {
  const std::vector<Eigen::Vector3d> p = allPoints(a), q = allPoints(b);
  double worst = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t j = i + 1; j < p.size(); ++j) {
      worst = std::max(worst, std::abs((p[i] - p[j]).norm() - (q[i] - q[j]).norm()));
    }
  }
  return worst;
}

double tubeDepth(const ExactEnvironment& env, const Points& rope, int j, double radius) {
  return env.tubeDepth(rope[j], rope[j + 1], radius, kOracleSpacing);
}

// Every accepted augmentation of the recordings in `examples` (`count` per recording and seed).
void checkAccepted(const fs::path& scene_file, const fs::path& examples,
                   const std::vector<std::uint64_t>& seeds, int count, int min_accepted) {
  const Scene scene = loadScene(scene_file);
  const SignedDistanceField sdf = sceneSdf(scene, defaultSdfCacheDir());
  const RobotModel robot = RobotModel::load(scene.robot);
  const EnvironmentGeometry geometry(scene);
  const RobotCollision collision(robot, geometry, &sdf);  // as the pipeline builds it
  const ExactEnvironment env = ExactEnvironment::fromScene(scene);
  const RobotSurfaceSampler sampler(robot, 0.01);
  const double radius = scene.rope.radius;
  const double tube_slack = scene.acceptance.max_tube_penetration + kOracleSpacing +
                            kTubeSampleSpacing;  // both sides' sampling bounds, rounded up

  int accepted = 0, checked_states = 0;
  for (const auto& entry : fs::directory_iterator(examples)) {
    if (entry.path().extension() != ".json") continue;
    const Example original = loadExample(entry.path(), scene.rope.points);
    for (std::uint64_t seed : seeds) {
      AugmentSettings settings;
      settings.count = count;
      settings.seed = seed;
      settings.trace = false;
      AugmentationProblem problem(scene, sdf, &robot, original);
      problem.enableExactChecks(geometry, &collision);
      problem.enableResimulation();
      std::vector<double> original_depth;
      for (const State& s : original.states) {
        for (int j = 0; j + 1 < scene.rope.points; ++j) {
          original_depth.push_back(tubeDepth(env, s.rope, j, radius));
        }
      }
      for (const AugmentationResult& r : augmentExample(problem, settings)) {
        if (!r.accepted()) continue;
        ++accepted;
        const std::string who =
            original.name + " seed " + std::to_string(seed) + " aug " + std::to_string(r.index);
        const Example& a = r.augmented;
        EXPECT_LT(maxDistanceChange(original, a), 1e-9) << who;
        ASSERT_EQ(a.states.size(), original.states.size()) << who;
        for (size_t s = 0; s < a.states.size(); ++s) {
          for (int j = 0; j + 1 < scene.rope.points; ++j) {
            const double allowed = std::max(0.0, original_depth[s * (scene.rope.points - 1) + j]);
            EXPECT_LE(tubeDepth(env, a.states[s].rope, j, radius), allowed + tube_slack)
                << who << " state " << s << " segment " << j;
          }
          std::vector<double> q;
          for (int j = 0; j < robot.jointCount(); ++j) {
            q.push_back(a.states[s].joints[problem.joint_from_example[j]]);
          }
          double deepest = 0;
          std::string link;
          for (const auto& sample : sampler.samples(q)) {
            const double d = env.depth(sample.p_W);
            if (d > deepest) std::tie(deepest, link) = std::make_pair(d, sample.link);
          }
          EXPECT_LE(deepest, 1e-3) << who << " state " << s << ": " << link;
          const std::array<Eigen::Vector3d, 2> tools = robot.toolPositions(q);
          for (int g = 0; g < 2; ++g) {
            const Eigen::Vector3d& held = a.states[s].rope[problem.held[g]];
            EXPECT_LE((tools[g] - held).norm(), scene.acceptance.max_ik_error) << who;
            EXPECT_LT((a.states[s].grippers[g] - held).norm(), 1e-9) << who;
          }
          ++checked_states;
        }
        const ResimulationError resim =
            resimulationError(sdf, ropeSimSettings(scene), problem.held, a);
        EXPECT_LE(resim.mean, problem.resimLimit()) << who;
      }
    }
  }
  EXPECT_GE(accepted, min_accepted);
  EXPECT_GE(checked_states, 3 * min_accepted);
}

TEST(AcceptedAugmentations, AreRigidClearOfTheEnvironmentReproducibleAndHeld) {
  // Sanitizer builds: seed 0 only (common/test_scale.h).
  const std::vector<std::uint64_t> seeds = testing_common::kSanitizedBuild
                                               ? std::vector<std::uint64_t>{0}
                                               : std::vector<std::uint64_t>{0, 1};
  checkAccepted(testing_common::sourceDir() / "scenes/engine_bay.json",
                testing_common::sourceDir() / "assets/examples", seeds, 8,
                testing_common::testScale(120, 60));
}

TEST(AcceptedAugmentations, HoldTheSameOnAGeneratedScene) {
  const fs::path dir = testing_common::freshDir("accepted_generated");
  const auto made = testing_common::runAugscope(
      {"generate-scene", "--seed", "5", "--out", (dir / "scene").string()});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  checkAccepted(dir / "scene/scene.json", dir / "scene/examples", {0},
                testing_common::testScale(8, 4), testing_common::testScale(60, 30));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace augment
