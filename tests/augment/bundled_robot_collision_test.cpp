// BundledRecordings.RobotClearOfEnvironment: in every state of every bundled recording
// (assets/examples/*.json), no part of the robot is inside the engine bay. Checked with the exact
// oracle (common/exact_geometry.h, no FCL, no SDF): the robot's visual surfaces are sampled every
// 1 cm (common/robot_surface.h: every surface point within 11.2 mm of a sample) at the recorded
// joints, and a sample whose signed distance is below −1 mm is a violation. One line is printed per
// (recording, state, link, part) with the deepest sample's depth.
// The robot's own check (robot_collision.h) uses FCL on the link meshes; this one shares nothing
// with it but the joint values.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>

#include "augment/example.h"
#include "augment/robot.h"
#include "augment/scene.h"
#include "common/exact_geometry.h"
#include "common/robot_surface.h"
#include "common/run_command.h"

namespace testing_common {
namespace {

namespace fs = std::filesystem;

constexpr double kSpacing = 0.01;    // metres between surface samples
constexpr double kTolerance = 1e-3;  // metres a sample may be inside

struct Violation {
  double depth = 0;
  int samples = 0;
  Eigen::Vector3d deepest_W = Eigen::Vector3d::Zero();
};

std::vector<double> robotOrder(const augment::Example& example, const augment::State& state,
                               const augment::RobotModel& robot) {
  std::vector<double> q;
  for (const std::string& name : robot.jointNames()) {
    const auto it = std::find(example.joint_names.begin(), example.joint_names.end(), name);
    q.push_back(state.joints.at(static_cast<size_t>(it - example.joint_names.begin())));
  }
  return q;
}

TEST(BundledRecordings, RobotClearOfEnvironment) {
  const augment::Scene scene = augment::loadScene(sourceDir() / "scenes/engine_bay.json");
  const ExactEnvironment env = ExactEnvironment::fromScene(scene);
  const augment::RobotModel robot = augment::RobotModel::load(scene.robot);
  const RobotSurfaceSampler sampler(robot, kSpacing);
  ASSERT_GT(env.triangleCount(), 0);
  ASSERT_GT(sampler.samplesPerState(), 10000u);

  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(sourceDir() / "assets/examples")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 9u);

  // (recording, state, link, part) → the deepest sample.
  std::map<std::tuple<std::string, int, std::string, std::string>, Violation> violations;
  int states = 0;
  long samples_checked = 0;
  for (const fs::path& file : files) {
    const augment::Example example = augment::loadExample(file, scene.rope.points);
    augment::checkJointNames(example, robot.jointNames(), file);
    ASSERT_FALSE(example.joint_names.empty()) << file;
    const auto start = std::chrono::steady_clock::now();
    for (size_t s = 0; s < example.states.size(); ++s) {
      for (const LinkSurfaceSample& sample :
           sampler.samples(robotOrder(example, example.states[s], robot))) {
        // signedDistance < −tolerance  ⇔  depth > tolerance (signedDistance is −depth inside);
        // depth() skips the distance of the (many) samples outside, which signedDistance computes.
        int part = -1;
        const double depth = env.depth(sample.p_W, &part);
        ++samples_checked;
        if (depth <= kTolerance) continue;
        Violation& v = violations[{file.stem().string(), static_cast<int>(s), sample.link,
                                   env.partName(part)}];
        ++v.samples;
        if (depth > v.depth) std::tie(v.depth, v.deepest_W) = std::make_tuple(depth, sample.p_W);
      }
      ++states;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%-22s %zu states, %zu samples per state, %.1f ms per state\n",
                file.stem().string().c_str(), example.states.size(), sampler.samplesPerState(),
                1e3 * seconds / static_cast<double>(example.states.size()));
  }
  EXPECT_GE(samples_checked, static_cast<long>(states) * 10000);
  EXPECT_GE(states, 27);

  for (const auto& [key, v] : violations) {
    const auto& [recording, state, link, part] = key;
    std::printf(
        "VIOLATION %s state %d: %s inside %s, depth %.1f mm (%d samples deeper than "
        "%.0f mm, deepest at %.3f %.3f %.3f)\n",
        recording.c_str(), state, link.c_str(), part.c_str(), 1e3 * v.depth, v.samples,
        1e3 * kTolerance, v.deepest_W.x(), v.deepest_W.y(), v.deepest_W.z());
  }
  EXPECT_TRUE(violations.empty()) << violations.size()
                                  << " (recording, state, link, part) with the robot inside the "
                                     "environment (listed above)";
}

}  // namespace
}  // namespace testing_common
