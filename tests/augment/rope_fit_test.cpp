// fit-rope's method (augment/recording_fit.h) on synthetic depth-camera clouds of the bundled
// recordings' true ropes (augment/synthetic_cloud.h): tube surface points, σ = 2 mm noise,
// outliers, occluded gaps of up to 8 cm, random order. The oracle is the truth the clouds were
// drawn from: the fitted point i against the recording's point i, by plain distances.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "augment/cloud_exclusion.h"
#include "augment/cloud_filter.h"
#include "augment/example.h"
#include "augment/raw_recording.h"
#include "augment/recording_fit.h"
#include "augment/rope_fit.h"
#include "augment/seeds.h"
#include "augment/synthetic_cloud.h"
#include "common/bundled_bay.h"
#include "common/exact_geometry.h"
#include "common/test_scale.h"
#include "core/input_error.h"

namespace {

namespace fs = std::filesystem;
using testing_common::bundledBay;
using testing_common::sourceDir;

constexpr int kBundledRecordings = 9;
constexpr int kBundledStates = 34;  // 7 recordings of 4 states, 2 of 3

std::vector<fs::path> bundledRecordings() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(sourceDir() / "assets/examples"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// State k's joints in the robot's order.
std::vector<std::vector<double>> robotJoints(const augment::Example& ex) {
  const augment::RobotModel& robot = *bundledBay().robot;
  std::vector<std::vector<double>> out;
  for (const augment::State& s : ex.states) {
    std::vector<double> q = robot.homeJoints();
    const auto names = robot.jointNames();
    for (size_t i = 0; i < names.size(); ++i)
      for (size_t j = 0; j < ex.joint_names.size(); ++j)
        if (ex.joint_names[j] == names[i]) q[i] = s.joints[j];
    out.push_back(q);
  }
  return out;
}

// The raw recording of a true one, in memory: its clouds drawn as writeSyntheticRawRecording does.
augment::RawRecording rawOf(const augment::Example& truth, const augment::SyntheticCloudOptions& o,
                            std::uint64_t seed) {
  augment::RawRecording raw;
  raw.file = truth.name + ".json";
  raw.example = truth;
  const std::uint64_t base = augment::splitmix64(seed ^ augment::fnv1a64(truth.name));
  for (size_t k = 0; k < truth.states.size(); ++k) {
    raw.clouds.push_back(
        augment::syntheticRopeCloud(truth.states[k].rope, bundledBay().scene.rope.radius, o,
                                    augment::splitmix64(base ^ static_cast<std::uint64_t>(k))));
    raw.cloud_names.push_back("state_" + std::to_string(k) + ".pcd");
    for (auto& p : raw.example.states[k].rope) p.setZero();
  }
  return raw;
}

std::vector<augment::StateFit> fit(const augment::RawRecording& raw,
                                   const augment::RecordingFitOptions& options = {}) {
  const testing_common::BundledBay& bay = bundledBay();
  const augment::CloudExclusion exclusion(&bay.sdf, options.environment_margin, bay.robot.get());
  return augment::fitRecording(raw, bay.scene, &exclusion, robotJoints(raw.example), options);
}

struct Errors {
  double mean = 0, max = 0;
};

Errors errors(const augment::Points& fitted, const augment::Points& truth) {
  Errors e;
  for (size_t i = 0; i < truth.size(); ++i) {
    const double d = (fitted[i] - truth[i]).norm();
    e.mean += d / static_cast<double>(truth.size());
    e.max = std::max(e.max, d);
  }
  return e;
}

// Fits every bundled state from clouds of these options; checks and prints the errors.
void expectEveryBundledStateRecovered(const augment::SyntheticCloudOptions& o, double max_mean,
                                      double max_max) {
  const auto files = bundledRecordings();
  ASSERT_EQ(static_cast<int>(files.size()), kBundledRecordings);
  int states = 0;
  double worst_mean = 0, worst_max = 0;
  for (const fs::path& file : files) {
    const augment::Example truth = augment::loadExample(file);
    const auto fits = fit(rawOf(truth, o, 7));
    ASSERT_EQ(fits.size(), truth.states.size());
    double rec_mean = 0, rec_max = 0;
    for (size_t k = 0; k < fits.size(); ++k) {
      ASSERT_EQ(fits[k].fit.rope.size(), truth.states[k].rope.size());
      const Errors e = errors(fits[k].fit.rope, truth.states[k].rope);
      EXPECT_LE(e.mean, max_mean) << file.filename() << " state " << k;
      EXPECT_LE(e.max, max_max) << file.filename() << " state " << k;
      EXPECT_TRUE(fits[k].rejections.empty())
          << file.filename() << " state " << k << ": " << fits[k].rejections.front();
      rec_mean = std::max(rec_mean, e.mean);
      rec_max = std::max(rec_max, e.max);
      ++states;
    }
    std::printf("%-28s %zu states: worst mean %.2f mm, max %.2f mm\n", file.filename().c_str(),
                fits.size(), 1e3 * rec_mean, 1e3 * rec_max);
    worst_mean = std::max(worst_mean, rec_mean);
    worst_max = std::max(worst_max, rec_max);
  }
  std::printf("all %d states: worst mean %.2f mm, worst max %.2f mm\n", states, 1e3 * worst_mean,
              1e3 * worst_max);
  EXPECT_EQ(states, kBundledStates);
}

TEST(FitRope, FindsBothGripperLinks) {
  const augment::CloudExclusion exclusion(nullptr, 0, bundledBay().robot.get());
  EXPECT_EQ(exclusion.gripperGeometries(), 2);
}

TEST(FitRope, RecoversEveryBundledStateWithFivePercentOutliers) {
  augment::SyntheticCloudOptions o;  // 2000 points, σ 2 mm, 5% outliers, two gaps of ≤ 8 cm
  expectEveryBundledStateRecovered(o, 0.005, 0.015);
}

TEST(FitRope, RecoversEveryBundledStateWithFifteenPercentOutliers) {
  augment::SyntheticCloudOptions o;
  o.outlier_share = 0.15;
  expectEveryBundledStateRecovered(o, 0.005, 0.015);
}

// Arc length along a polyline of the point of it nearest q (brute force over its segments).
double arcLengthAlong(const augment::Points& rope, const Eigen::Vector3d& q) {
  double best = INFINITY, at = 0, s = 0;
  for (size_t i = 1; i < rope.size(); ++i) {
    const Eigen::Vector3d ab = rope[i] - rope[i - 1];
    const double t = std::clamp((q - rope[i - 1]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double d = (rope[i - 1] + t * ab - q).norm();
    if (d < best) {
      best = d;
      at = s + t * ab.norm();
    }
    s += ab.norm();
  }
  return at;
}

// The same index is the same material point in every state as the rope moves: fitted point i
// lies on the true rope within 1 cm of rope length of true point i (measured along the true
// rope, so a bridge that misses the shape inside a gap does not count against identity).
TEST(FitRope, KeepsPointIdentityAcrossStates) {
  int states = 0, prior_wins = 0;
  double worst = 0;
  for (const fs::path& file : bundledRecordings()) {
    const augment::Example truth = augment::loadExample(file);
    const auto fits = fit(rawOf(truth, augment::SyntheticCloudOptions{}, 11));
    for (size_t k = 0; k < fits.size(); ++k) {
      prior_wins += fits[k].fit.diagnostics.from_prior;
      const augment::Points& rope = truth.states[k].rope;
      double state_worst = 0;
      for (size_t i = 0; i < rope.size(); ++i) {
        const double shift =
            std::abs(arcLengthAlong(rope, fits[k].fit.rope[i]) - arcLengthAlong(rope, rope[i]));
        state_worst = std::max(state_worst, shift);
      }
      EXPECT_LE(state_worst, 0.01) << file.filename() << " state " << k;
      worst = std::max(worst, state_worst);
      ++states;
    }
  }
  EXPECT_EQ(states, kBundledStates);
  std::printf(
      "%d states: point i at most %.2f mm of rope from true point i; the prior's "
      "refinement kept in %d\n",
      states, 1e3 * worst, prior_wins);
}

// Fitted points are equally spaced by arc length, with the ends at the grippers.
TEST(FitRope, SpacesPointsEquallyBetweenTheGrippers) {
  const augment::Example truth =
      augment::loadExample(sourceDir() / "assets/examples/draped_engine.json");
  const auto fits = fit(rawOf(truth, augment::SyntheticCloudOptions{}, 3));
  ASSERT_EQ(fits.size(), 4u);
  for (size_t k = 0; k < fits.size(); ++k) {
    const augment::Points& rope = fits[k].fit.rope;
    ASSERT_EQ(rope.size(), 25u);
    EXPECT_EQ(rope.front(), truth.states[k].grippers[0]);
    EXPECT_EQ(rope.back(), truth.states[k].grippers[1]);
    std::vector<double> segments;
    for (size_t i = 1; i < rope.size(); ++i) segments.push_back((rope[i] - rope[i - 1]).norm());
    const auto [lo, hi] = std::minmax_element(segments.begin(), segments.end());
    // Chords of equal arcs: shorter where the curve bends, by a fraction of a millimetre here.
    EXPECT_LT(*hi - *lo, 0.002) << "state " << k;
    EXPECT_NEAR(fits[k].fit.diagnostics.stretch, 1.0, 0.05) << "state " << k;
    EXPECT_GT(fits[k].fit.diagnostics.coverage, 0.7) << "state " << k;
  }
}

// A cloud of the rope's tube (σ = 2 mm, no outliers) without its points from arc length `from` to
// `to`: one occluded gap, placed by hand.
augment::Points cloudWithGap(const augment::Points& rope, double from, double to) {
  augment::SyntheticCloudOptions o;
  o.gaps = 0;
  o.outlier_share = 0;
  augment::Points cloud = augment::syntheticRopeCloud(rope, 0.01, o, 5);
  std::erase_if(cloud, [&](const Eigen::Vector3d& q) {
    const double s = arcLengthAlong(rope, q);
    return s > from && s < to;
  });
  return cloud;
}

// Occluded spans are where the cloud has its gaps: a cloud with one 8 cm gap in the middle and no
// outliers reports one span of about that length there.
TEST(FitRope, ReportsTheOccludedSpan) {
  const augment::Example truth =
      augment::loadExample(sourceDir() / "assets/examples/hanging_free.json");
  const augment::Points& rope = truth.states[0].rope;
  const augment::Points cloud = cloudWithGap(rope, 0.36, 0.44);
  augment::RawRecording raw;
  raw.file = "gap.json";
  raw.example = truth;
  raw.example.states.resize(1);
  raw.clouds = {cloud};
  raw.cloud_names = {"gap.pcd"};
  const auto fits = fit(raw);
  ASSERT_EQ(fits.size(), 1u);
  const auto& spans = fits[0].fit.diagnostics.occluded;
  double longest = 0, centre = 0;
  for (const auto& span : spans)
    if (span.end - span.begin > longest) {
      longest = span.end - span.begin;
      centre = (span.begin + span.end) / 2;
    }
  // The tube's points reach r + 1 cm past each edge of the gap: the uncovered part is shorter.
  EXPECT_GT(longest, 0.08 - 2 * 0.02 - 0.01);
  EXPECT_LT(longest, 0.08 + 0.01);
  EXPECT_NEAR(centre, 0.4, 0.02);
}

// The deepest the tube reaches into the environment at any of the rope's points, r − the point's
// exact signed distance over the meshes' triangles (not the field the fit pushes out with). At the
// points, not along the chords between them: a chord over an edge cuts it even for the true rope.
double deepestTube(const testing_common::ExactEnvironment& env, const augment::Points& rope,
                   double radius) {
  double deepest = -INFINITY;
  for (const Eigen::Vector3d& p : rope) deepest = std::max(deepest, radius - env.signedDistance(p));
  return deepest;
}

// A gap over the engine's edge (draped_engine_seed7 state 0, where the rope leaves the top face
// and hangs down its side): the bridge of the bending and length terms alone cuts the corner
// through the engine; with the scene's field the fit stays out, about as far as the true rope.
TEST(FitRope, BridgesAGapOverAnEdgeOutsideTheEnvironment) {
  const testing_common::BundledBay& bay = bundledBay();
  const augment::Example truth =
      augment::loadExample(sourceDir() / "assets/examples/draped_engine_seed7.json");
  const augment::Points& rope = truth.states[0].rope;
  const augment::Points cloud = cloudWithGap(rope, 0.25, 0.33);
  const double r = bay.scene.rope.radius;
  const testing_common::ExactEnvironment env =
      testing_common::ExactEnvironment::fromScene(bay.scene);
  const double true_depth = deepestTube(env, rope, r);
  augment::RopeFitInput in =
      augment::ropeFitInput(bay.scene, cloud, truth.states[0].grippers, nullptr, nullptr);
  augment::RopeFitOptions step_2_only;  // the settling (step 4) would push the hidden points too
  step_2_only.settle_occluded = false;
  const augment::RopeFit alone = augment::fitRope(in, step_2_only);
  in.environment = &bay.sdf;
  const augment::RopeFit kept_out = augment::fitRope(in, step_2_only);
  ASSERT_TRUE(alone.error.empty()) << alone.error;
  ASSERT_TRUE(kept_out.error.empty()) << kept_out.error;
  const double alone_depth = deepestTube(env, alone.rope, r);
  const double kept_depth = deepestTube(env, kept_out.rope, r);
  const Errors alone_errors = errors(alone.rope, rope), kept_errors = errors(kept_out.rope, rope);
  std::printf(
      "deepest tube: true rope %.2f mm, fitted without the field %.2f mm (max error %.2f mm), "
      "with it %.2f mm (max error %.2f mm)\n",
      1e3 * true_depth, 1e3 * alone_depth, 1e3 * alone_errors.max, 1e3 * kept_depth,
      1e3 * kept_errors.max);
  EXPECT_GT(alone_depth, true_depth + 0.004);  // the case is one that cuts the corner
  EXPECT_LE(kept_depth, true_depth + 0.002);   // 2 mm: the field's interpolation error at an edge
  EXPECT_LT(kept_errors.max, alone_errors.max);
  EXPECT_LE(kept_errors.max, 0.015);
}

// Two states of other cloud seeds whose gaps hide a bend of a rope lying on a surface, where the
// bridge of step 2 misses the bend by more than 15 mm: on_platform state 1 of seed 2 (a 6.5 cm gap
// in a bend of about 100°) and on_platform_push state 3 of seed 5 (the tip of a hook by the right
// gripper). Settled (step 4), the hidden points come within 10 mm of the truth.
TEST(FitRope, SettlesTheHiddenPointsOfABend) {
  const struct {
    const char* recording;
    std::uint64_t seed;
    size_t state;
  } cases[] = {{"on_platform", 2, 1}, {"on_platform_push", 5, 3}};
  for (const auto& c : cases) {
    const augment::Example truth = augment::loadExample(sourceDir() / "assets/examples" /
                                                        (std::string(c.recording) + ".json"));
    const augment::RawRecording raw = rawOf(truth, augment::SyntheticCloudOptions{}, c.seed);
    augment::RecordingFitOptions bridged_only;
    bridged_only.fit.settle_occluded = false;
    const auto bridged = fit(raw, bridged_only), settled = fit(raw);
    ASSERT_GT(bridged.size(), c.state);
    ASSERT_GT(settled.size(), c.state);
    const augment::Points& rope = truth.states[c.state].rope;
    const Errors b = errors(bridged[c.state].fit.rope, rope);
    const Errors s = errors(settled[c.state].fit.rope, rope);
    std::printf(
        "%s seed %d state %zu: bridged mean %.2f max %.2f mm, settled mean %.2f max %.2f mm\n",
        c.recording, static_cast<int>(c.seed), c.state, 1e3 * b.mean, 1e3 * b.max, 1e3 * s.mean,
        1e3 * s.max);
    EXPECT_GT(b.max, 0.015) << c.recording;  // the case still is one the bridge misses
    EXPECT_LE(s.max, 0.010) << c.recording;
  }
}

// A loop by a gripper with a gap in it: the fresh ordering can take the loop's nodes in another
// order and explain the cloud a little better than the previous state's fit does, the points then
// a centimetre or more off along the rope. Which cloud seeds do that is chaotic (it differs between
// compilers), so every seed is tried: wherever the residual alone picks a fit more than 10 mm off
// on average, the walks from the grippers must pick one within the bounds or reject the state.
TEST(FitRope, AMisorderedLoopIsFixedOrRejected) {
  const augment::Example truth =
      augment::loadExample(sourceDir() / "assets/examples/on_platform_push.json");
  augment::RecordingFitOptions residual_only;
  residual_only.fit.walk_disagreement_weight = 0;
  int cases = 0, fixed = 0;
  const int seeds = testing_common::testScale(20, 5);
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    const augment::RawRecording raw = rawOf(truth, augment::SyntheticCloudOptions{}, seed);
    const auto by_residual = fit(raw, residual_only), by_both = fit(raw);
    ASSERT_EQ(by_residual.size(), truth.states.size());
    ASSERT_EQ(by_both.size(), truth.states.size());
    for (size_t k = 0; k < truth.states.size(); ++k) {
      const Errors r = errors(by_residual[k].fit.rope, truth.states[k].rope);
      if (r.mean <= 0.010) continue;
      ++cases;
      const Errors b = errors(by_both[k].fit.rope, truth.states[k].rope);
      const bool rejected = !by_both[k].rejections.empty();
      const bool within = b.mean <= 0.005 && b.max <= 0.015;
      fixed += within;
      std::printf(
          "seed %d state %zu: by the residual mean %.2f mm; with the walks mean %.2f max "
          "%.2f mm, walks %.1f mm apart%s\n",
          static_cast<int>(seed), k, 1e3 * r.mean, 1e3 * b.mean, 1e3 * b.max,
          1e3 * by_both[k].fit.diagnostics.walk_disagreement, rejected ? ", rejected" : "");
      EXPECT_TRUE(within || rejected) << "seed " << seed << " state " << k;
    }
  }
  EXPECT_GE(cases, 1) << "no seed misorders a loop: the property was not tried";
  EXPECT_GE(fixed, 1) << "the score fixed none: only the threshold acted";
}

TEST(FitRope, IsDeterministic) {
  const augment::Example truth =
      augment::loadExample(sourceDir() / "assets/examples/snagged_tank.json");
  const auto a = fit(rawOf(truth, augment::SyntheticCloudOptions{}, 9));
  const auto b = fit(rawOf(truth, augment::SyntheticCloudOptions{}, 9));
  ASSERT_EQ(a.size(), 4u);
  for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].fit.rope, b[k].fit.rope);
}

TEST(FitRope, SyntheticCloudsFollowTheirSeed) {
  const augment::Points rope =
      augment::loadExample(sourceDir() / "assets/examples/on_platform.json").states[0].rope;
  augment::SyntheticCloudOptions o;
  const auto a = augment::syntheticRopeCloud(rope, 0.01, o, 1);
  EXPECT_EQ(a, augment::syntheticRopeCloud(rope, 0.01, o, 1));
  EXPECT_NE(a, augment::syntheticRopeCloud(rope, 0.01, o, 2));
  EXPECT_EQ(static_cast<int>(a.size()), o.points);
}

// Bad clouds: the method's error names the reason; fitRecording turns it into an core::InputError
// naming the file and the state.
std::string fitError(const augment::Points& cloud) {
  const augment::Example truth =
      augment::loadExample(sourceDir() / "assets/examples/hanging_free.json");
  augment::RawRecording raw;
  raw.file = "bad.json";
  raw.example = truth;
  raw.clouds = {augment::syntheticRopeCloud(truth.states[0].rope, 0.01, {}, 1), cloud};
  raw.example.states.resize(2);
  raw.cloud_names = {"good.pcd", "bad.pcd"};
  try {
    fit(raw);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FitRope, RejectsCloudsWithoutARope) {
  EXPECT_EQ(fitError({}), "bad.json: states[1].rope.cloud (bad.pcd): the cloud is empty");
  augment::Rng rng(3);
  augment::Points scattered;
  for (int i = 0; i < 500; ++i)
    scattered.emplace_back(rng.uniform(-0.5, 0.5), rng.uniform(0.2, 1.2), rng.uniform(0, 0.8));
  EXPECT_NE(fitError(scattered).find("states[1].rope.cloud (bad.pcd): no rope-sized cluster"),
            std::string::npos)
      << fitError(scattered);
  const augment::Example truth =
      augment::loadExample(sourceDir() / "assets/examples/hanging_free.json");
  augment::Points far = augment::syntheticRopeCloud(truth.states[1].rope, 0.01, {}, 2);
  for (auto& p : far) p.z() += 0.5;
  EXPECT_NE(fitError(far).find("states[1].rope.cloud (bad.pcd): the rope's points are"),
            std::string::npos)
      << fitError(far);
  augment::Points nan = augment::syntheticRopeCloud(truth.states[1].rope, 0.01, {}, 2);
  nan[7].y() = NAN;
  EXPECT_EQ(fitError(nan),
            "bad.json: states[1].rope.cloud (bad.pcd): point 7 has a non-finite coordinate");
}

TEST(FitRope, RawRecordingNamesTheStateOfABadFile) {
  const fs::path dir = fs::temp_directory_path() / ("augscope_raw_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const augment::Example truth =
      augment::loadExample(sourceDir() / "assets/examples/on_platform.json");
  const fs::path file = augment::writeSyntheticRawRecording(
      truth, sourceDir() / "assets/examples/on_platform.json", dir, 0.01, {}, 1);
  const augment::RawRecording raw = augment::loadRawRecording(file, 25);
  ASSERT_EQ(raw.clouds.size(), 3u);
  EXPECT_EQ(raw.clouds[0].size(), 2000u);
  fs::remove(dir / "on_platform_state_002.pcd");
  try {
    augment::loadRawRecording(file, 25);
    ADD_FAILURE() << "a missing cloud was read";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("on_platform.json: states[2].rope.cloud "
                                         "(on_platform_state_002.pcd)"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
