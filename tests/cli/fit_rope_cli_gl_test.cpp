// `augscope fit-rope` output drawn: a fitted recording augments, renders and evaluates like a
// bundled one, --figure draws the fit, and `render --cloud` draws the raw clouds where they project
// and the spans the fit bridged.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "augment/raw_recording.h"
#include "cli/fit_rope_fixture.h"
#include "cli/replayed_run.h"
#include "common/image_difference.h"
#include "common/rope_projection.h"
#include "viz/frame_scene.h"

namespace {

namespace fs = std::filesystem;
using testing_common::countColor;
using namespace fit_rope_cli;
using testing_common::runAugscope;
using testing_common::testCacheDir;

// A fitted recording is a recording: augment, render and evaluate take it as they take a bundled
// one.
TEST_F(FitRopeCommand, FitsAugmentsRendersAndEvaluates) {
  const fs::path raw = writeRaw(bundled("draped_engine"), dir_ / "raw");
  const fs::path one = dir_ / "one" / "draped_engine.json";
  const auto f =
      runAugscope({"fit-rope", raw.string(), "--out", one.string(), "--cache", testCacheDir()});
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const fs::path run = dir_ / "run";
  const auto a = runAugscope({"augment", one.string(), "-n", "2", "--seed", "1", "--cache",
                              testCacheDir(), "--out", run.string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto r = runAugscope({"render", run.string(), "--size", "320x240", "--cache",
                              testCacheDir(), "--out", (dir_ / "step.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(fs::file_size(dir_ / "step.png"), 1000u);
  const auto v = runAugscope({"evaluate", run.string(), "--bootstrap", "50", "--cache",
                              testCacheDir(), "--out", (dir_ / "eval").string()});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_FALSE(testing_common::filesIn(dir_ / "eval").empty());
}

TEST_F(FitRopeCommand, RenderCloudDrawsTheCloudWhereItProjectsAndTheBridgedSpans) {
  const fs::path raw = writeRaw(bundled("draped_engine"), dir_ / "raw");
  const fs::path fitted = dir_ / "fitted" / "draped_engine.json";
  auto r =
      runAugscope({"fit-rope", raw.string(), "--out", fitted.string(), "--cache", testCacheDir()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path run = dir_ / "run";
  r = runAugscope({"augment", fitted.string(), "-n", "1", "--seed", "1", "--cache", testCacheDir(),
                   "--out", run.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto draw = [&](const std::string& name, bool cloud) {
    std::vector<std::string> args = {"render",
                                     run.string(),
                                     "--step",
                                     "last",
                                     "--objectives",
                                     "none",
                                     "--no-robot",
                                     "--no-original",
                                     "--no-target",
                                     "--size",
                                     "640x360",
                                     "--cache",
                                     testCacheDir(),
                                     "--mask",
                                     (dir_ / (name + "_mask.png")).string(),
                                     "--camera-json",
                                     (dir_ / (name + ".json")).string(),
                                     "--out",
                                     (dir_ / (name + ".png")).string()};
    if (cloud) args.push_back("--cloud");
    const auto result = runAugscope(args);
    EXPECT_EQ(result.exit_code, 0) << result.err;
  };
  draw("with", true);
  draw("without", false);
  const cv::Mat mask = cv::imread((dir_ / "with_mask.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat plain = cv::imread((dir_ / "without_mask.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.type(), CV_16UC1);
  ASSERT_EQ(plain.type(), CV_16UC1);

  // The oracle: the raw clouds as the PCD files hold them, moved by the last step's transform (the
  // augmentation's, far from the identity), projected with the camera the render wrote.
  const augment::RawRecording clouds = augment::loadRawRecording(raw, 25);
  const augment::AugmentationRun replayed = testing_common::replayedRun(run);
  const augment::RigidTransform& X = replayed.augmentations.at(0).trace.steps.back().X;
  ASSERT_GT(X.tangent().norm(), 0.02);
  const testing_common::PinholeCamera camera = testing_common::readCameraJson(dir_ / "with.json");
  cv::Mat near(mask.size(), CV_8U, cv::Scalar(0));
  int projected = 0;
  for (const augment::Points& cloud : clouds.clouds) {
    for (const Eigen::Vector3d& p : cloud) {
      const auto uv = camera.project(X.apply(p, replayed.centroid));
      if (!uv) continue;
      cv::circle(near, cv::Point(std::lround(uv->x()), std::lround(uv->y())), 3, 255, -1);
      ++projected;
    }
  }
  ASSERT_GT(projected, 4000);  // 4 states of 2,000 points, most in view
  int cloud_pixels = 0, stray = 0;
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      if (mask.at<std::uint16_t>(v, u) != viz::FrameScene::kCloudId) continue;
      ++cloud_pixels;
      stray += near.at<std::uint8_t>(v, u) == 0;
    }
  }
  std::printf("cloud pixels %d (%d farther than 3 px from a projected point)\n", cloud_pixels,
              stray);
  EXPECT_GT(cloud_pixels, 1000);
  EXPECT_EQ(stray, 0);
  EXPECT_EQ(cv::countNonZero(plain == viz::FrameScene::kCloudId), 0);

  // The fit bridged the clouds' gaps (two per state): orange with --cloud, none without.
  const nlohmann::json fit = nlohmann::json::parse(testing_common::slurp(fitted)).at("fit");
  size_t spans = 0;
  for (const nlohmann::json& state : fit.at("states")) spans += state.at("occluded").size();
  ASSERT_GE(spans, 4u);
  const cv::Vec3i orange{255, 140, 0};
  const int with = countColor(cv::imread((dir_ / "with.png").string()), orange, 40);
  const int without = countColor(cv::imread((dir_ / "without.png").string()), orange, 40);
  std::printf("occluded spans %zu: orange pixels %d with --cloud, %d without\n", spans, with,
              without);
  EXPECT_GT(with, 300);
  EXPECT_LT(without, 20);
}

TEST_F(FitRopeCommand, RenderCloudOfARecordingThatWasNotFittedExits2) {
  const auto a = runAugscope({"augment", bundled("hanging_free").string(), "-n", "1", "--cache",
                              testCacheDir(), "--out", (dir_ / "run").string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto r = runAugscope({"render", (dir_ / "run").string(), "--cloud", "--cache",
                              testCacheDir(), "--out", (dir_ / "x.png").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(testing_common::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("hanging_free.json: has no \"fit\" block"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(FitRopeCommand, DrawsTheFigure) {
  const fs::path raw = writeRaw(bundled("hanging_free"), dir_ / "raw");
  const fs::path png = dir_ / "fit.png";
  const auto r = runAugscope({"fit-rope", raw.string(), "--out", (dir_ / "fit.json").string(),
                              "--figure", png.string(), "--cache", testCacheDir()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(fs::file_size(png), 10000u);
}

}  // namespace
