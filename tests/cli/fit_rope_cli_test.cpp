// `augscope fit-rope` end to end, on raw recordings of synthetic depth-camera clouds drawn from
// known ropes (augment/synthetic_cloud.h): the fitted recording is a standard one whose points are
// within the error bounds of the truth (the truth is the oracle), the same bytes for any thread
// count (fit_rope_cli_gl_test.cpp: it augments, renders and evaluates like a bundled one). Bad
// clouds give one line naming the file and the state, exit code 2 and no output. A generated scene
// (`augscope generate-scene`) is fitted too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "augment/example.h"
#include "augment/scene.h"
#include "augment/seeds.h"
#include "augment/synthetic_cloud.h"
#include "cli/fit_rope_fixture.h"
#include "common/run_command.h"
#include "common/scene_copy.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;
using testing_common::testCacheDir;
using namespace fit_rope_cli;

struct Errors {
  double mean = 0, max = 0;  // the worst state's mean and the largest point error
  int states = 0;
};

// One state's errors: the mean and the largest distance from fitted point i to true point i.
Errors stateErrors(const augment::Points& fitted, const augment::Points& truth) {
  Errors e;
  for (size_t i = 0; i < truth.size(); ++i) {
    const double d = (fitted[i] - truth[i]).norm();
    e.mean += d / static_cast<double>(truth.size());
    e.max = std::max(e.max, d);
  }
  e.states = 1;
  return e;
}

Errors errorsAgainst(const fs::path& fitted_file, const fs::path& truth_file, int points = 25) {
  const augment::Example fitted = augment::loadExample(fitted_file, points);
  const augment::Example truth = augment::loadExample(truth_file, points);
  Errors e;
  EXPECT_EQ(fitted.states.size(), truth.states.size());
  for (size_t k = 0; k < std::min(fitted.states.size(), truth.states.size()); ++k) {
    const Errors state = stateErrors(fitted.states[k].rope, truth.states[k].rope);
    e.mean = std::max(e.mean, state.mean);
    e.max = std::max(e.max, state.max);
    ++e.states;
  }
  return e;
}

TEST_F(FitRopeCommand, FitsTheSameForAnyThreadCount) {
  const fs::path raw = writeRaw(bundled("draped_engine"), dir_ / "raw");
  const fs::path one = dir_ / "one" / "draped_engine.json",
                 two = dir_ / "two" / "draped_engine.json";
  const auto r1 = runAugscope({"fit-rope", raw.string(), "--out", one.string(), "--threads", "1",
                               "--cache", testCacheDir()});
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const auto r2 = runAugscope({"fit-rope", raw.string(), "--out", two.string(), "--threads", "2",
                               "--cache", testCacheDir()});
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_TRUE(slurp(one) == slurp(two)) << "the thread count changed the output";

  const Errors e = errorsAgainst(one, bundled("draped_engine"));
  EXPECT_EQ(e.states, 4);
  EXPECT_LE(e.mean, 0.005);
  EXPECT_LE(e.max, 0.015);
  const nlohmann::json doc = nlohmann::json::parse(slurp(one));
  ASSERT_EQ(doc.at("fit").at("states").size(), 4u);
  for (const auto& state : doc["fit"]["states"]) {
    EXPECT_GT(state.at("coverage").get<double>(), 0.7);
    EXPECT_LT(state.at("residual_mean").get<double>(), 0.004);
    EXPECT_TRUE(state.at("rejections").empty());
  }
}

// Bad clouds: one line naming the file and the state, exit code 2, nothing written.
TEST_F(FitRopeCommand, RefusesBadCloudsWithOneLine) {
  const fs::path raw = writeRaw(bundled("hanging_free"), dir_ / "raw");
  const fs::path pcd = dir_ / "raw" / "hanging_free_state_002.pcd";
  const std::string good = slurp(pcd);
  const auto expectRefused = [&](const std::string& what, const std::string& needle) {
    SCOPED_TRACE(what);
    const fs::path out = dir_ / "out.json";
    const auto r =
        runAugscope({"fit-rope", raw.string(), "--out", out.string(), "--cache", testCacheDir()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(testing_common::lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("hanging_free.json: states[2].rope.cloud (hanging_free_state_002.pcd)"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  };
  fs::remove(pcd);
  expectRefused("missing", "not found");
  std::ofstream(pcd).close();
  expectRefused("empty file", "empty");
  std::ofstream(pcd) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                        "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0.5 0.2\nnan 0.5 0.2\n";
  expectRefused("NaN", "non-finite");
  // Scattered points only: no rope-sized cluster.
  augment::Rng rng(3);
  augment::Points scattered;
  for (int i = 0; i < 300; ++i)
    scattered.emplace_back(rng.uniform(-0.5, 0.5), rng.uniform(0.2, 1.2), rng.uniform(0, 0.8));
  augment::writePcdPoints(scattered, pcd);
  expectRefused("scattered", "no rope-sized cluster");
  // The rope lifted half a metre: far from both grippers.
  augment::Points lifted = augment::syntheticRopeCloud(
      augment::loadExample(bundled("hanging_free")).states[2].rope, 0.01, {}, 3);
  for (auto& p : lifted) p.z() += 0.5;
  augment::writePcdPoints(lifted, pcd);
  expectRefused("far", "from the nearer gripper");
  std::ofstream(pcd) << good;
  const auto ok = runAugscope(
      {"fit-rope", raw.string(), "--out", (dir_ / "out.json").string(), "--cache", testCacheDir()});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// States beyond the scene's fit thresholds: one line each, exit 1, nothing written.
TEST_F(FitRopeCommand, RejectsStatesBeyondTheScenesThresholds) {
  const fs::path copy = testing_common::writeSceneCopy(dir_ / "scene", [](nlohmann::json& scene) {
    scene["fit"] = {{"min_coverage", 0.999}};
  });
  const fs::path raw = writeRaw(bundled("on_platform"), dir_ / "raw");
  const fs::path out = dir_ / "out.json";
  const auto r = runAugscope({"fit-rope", raw.string(), "--scene", copy.string(), "--out",
                              out.string(), "--cache", testCacheDir()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(testing_common::lineCount(r.err), 4) << r.err;  // 3 states and the summary
  EXPECT_NE(r.err.find("states[0] (on_platform_state_000.pcd) rejected: coverage"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// A loop by the right gripper with a gap in it (cloud seed 15 of on_platform_push): in state 2
// the fit lacks the loop's length where the rope has it, and the walks from the grippers disagree.
// Which states cross the threshold differs slightly between compilers, so the test holds what must
// hold for any: each rejected state is one line naming its walks, nothing is written, some
// rejected state is truly beyond the bounds, and every accepted state is within them.
TEST_F(FitRopeCommand, RejectsAStateWhoseWalksDisagree) {
  const fs::path file = bundled("on_platform_push");
  const augment::Example truth = augment::loadExample(file);
  const fs::path raw = augment::writeSyntheticRawRecording(truth, file, dir_ / "raw", 0.01, {}, 15);
  const fs::path out = dir_ / "out.json";
  const auto r =
      runAugscope({"fit-rope", raw.string(), "--out", out.string(), "--cache", testCacheDir()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(fs::exists(out));
  const auto allowed = runAugscope({"fit-rope", raw.string(), "--out", out.string(), "--cache",
                                    testCacheDir(), "--allow-rejected"});
  ASSERT_EQ(allowed.exit_code, 0) << allowed.err;
  const augment::Example fitted = augment::loadExample(out);
  const nlohmann::json doc = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(fitted.states.size(), 4u);
  ASSERT_EQ(doc.at("fit").at("states").size(), 4u);
  int rejected = 0, rejected_beyond = 0;
  for (size_t k = 0; k < 4; ++k) {
    const Errors e = stateErrors(fitted.states[k].rope, truth.states[k].rope);
    const bool is_rejected = !doc["fit"]["states"][k].at("rejections").empty();
    std::printf("state %zu: mean %.2f max %.2f mm%s\n", k, 1e3 * e.mean, 1e3 * e.max,
                is_rejected ? ", rejected" : "");
    if (is_rejected) {
      ++rejected;
      rejected_beyond += e.mean > 0.005 || e.max > 0.015;
      const std::string line = "states[" + std::to_string(k) + "] (on_platform_push_state_00" +
                               std::to_string(k) + ".pcd) rejected: the walks from the grippers";
      EXPECT_NE(r.err.find(line), std::string::npos) << r.err;
    } else {
      EXPECT_LE(e.mean, 0.005) << "state " << k;
      EXPECT_LE(e.max, 0.015) << "state " << k;
    }
  }
  EXPECT_EQ(testing_common::lineCount(r.err), rejected + 1) << r.err;  // and the summary
  EXPECT_GE(rejected_beyond, 1);
}

// A scene of `augscope generate-scene`: every recording, every state, within the bounds.
TEST_F(FitRopeCommand, FitsAGeneratedScene) {
  const fs::path scene_dir = dir_ / "scene";
  const auto g = runAugscope(
      {"generate-scene", "--seed", "3", "--out", scene_dir.string(), "--cache", testCacheDir()});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const augment::Scene scene = augment::loadScene(scene_dir / "scene.json");
  int recordings = 0, states = 0;
  double worst_mean = 0, worst_max = 0;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(scene_dir / "examples"))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    const augment::Example truth = augment::loadExample(file, scene.rope.points);
    const fs::path raw =
        augment::writeSyntheticRawRecording(truth, file, dir_ / "raw", scene.rope.radius, {}, 5);
    const fs::path out = dir_ / "fitted" / file.filename();
    const auto r =
        runAugscope({"fit-rope", raw.string(), "--out", out.string(), "--cache", testCacheDir()});
    ASSERT_EQ(r.exit_code, 0) << file << ": " << r.err;
    const Errors e = errorsAgainst(out, file, scene.rope.points);
    EXPECT_LE(e.mean, 0.005) << file;
    EXPECT_LE(e.max, 0.015) << file;
    std::printf("%-32s %d states: worst mean %.2f mm, max %.2f mm\n", file.filename().c_str(),
                e.states, 1e3 * e.mean, 1e3 * e.max);
    worst_mean = std::max(worst_mean, e.mean);
    worst_max = std::max(worst_max, e.max);
    states += e.states;
    ++recordings;
  }
  std::printf("generated scene 3: %d recordings, %d states: worst mean %.2f mm, max %.2f mm\n",
              recordings, states, 1e3 * worst_mean, 1e3 * worst_max);
  EXPECT_GE(recordings, 4);
  EXPECT_GE(states, 3 * recordings);
}

}  // namespace
