// What the export-web tests share (export_web_test.cpp, export_web_gl_test.cpp): headless chromium
// and one exported run of the bundled draped-over-engine recording.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>
#include <vector>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "common/rope_projection.h"
#include "common/run_command.h"
#include "common/skip_unless_ci.h"
#include "replayed_run.h"

namespace export_web {

namespace fs = std::filesystem;
using testing_common::CommandResult;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;
using testing_common::testCacheDir;

inline constexpr int kWidth = 1280, kHeight = 720;

// Debian's chromium-headless-shell: Chromium's engine without the browser around it (the "old"
// headless mode), which loads a page in a third of the wall time of `chromium --headless`.
inline fs::path chromiumBinary() {
  if (const char* env = std::getenv("AUGSCOPE_CHROMIUM")) return env;
  return "/usr/bin/chromium-headless-shell";
}

// Runs headless chromium on a page with the given extra arguments (--screenshot=..., --dump-dom),
// in a profile of its own (tests may run in parallel). Root needs --no-sandbox; software WebGL
// (SwiftShader) must be asked for since Chromium 137. WebGL still draws through SwiftShader with
// GPU compositing off; only the page's layers are composited in software, which saves another
// second per page.
inline CommandResult chromium(const std::string& url, std::vector<std::string> args) {
  const fs::path profile = testing_common::freshDir("chromium_profile");
  std::vector<std::string> all = {
      "--headless",
      "--no-sandbox",
      "--enable-unsafe-swiftshader",
      "--use-angle=swiftshader",
      "--disable-gpu-compositing",
      "--no-first-run",
      "--disable-extensions",
      "--hide-scrollbars",
      "--user-data-dir=" + profile.string(),
      "--window-size=" + std::to_string(kWidth) + "," + std::to_string(kHeight)};
  all.insert(all.end(), args.begin(), args.end());
  all.push_back(url);
  CommandResult r = testing_common::runProgram(chromiumBinary(), all);
  fs::remove_all(profile);
  return r;
}

using testing_common::PinholeCamera;
using testing_common::readCameraJson;
using testing_common::ropeMask;

// Everything but the rope and the scene hidden, panels off (the canvas fills the window).
inline const std::string kRopeOnly =
    "&hide=target,bbox,valid,occupancy,delta_min_distance,robot,total,original,target_ghost,"
    "robot_model,grippers,workspace,contacts,penetrations&camera=engine&ui=0";

// One run of the bundled draped-over-engine recording (3 augmentations with traces, seed 0) and
// its export, shared by the tests of this process.
class ExportWeb : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = testing_common::freshDir("export_web");
    auto r = runAugscope({"augment", (sourceDir() / "assets/examples/draped_engine.json").string(),
                          "-n", "3", "--seed", "0", "--cache", testCacheDir(), "--out",
                          (root_ / "run").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = runAugscope({"export-web", (root_ / "run").string(), "--cache", testCacheDir(), "--out",
                     (root_ / "web").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override {
    if (!fs::exists(chromiumBinary())) {
      AUGSCOPE_SKIP_UNLESS_CI(
          chromiumBinary().string() +
          " not found (scripts/install_deps.sh installs Debian's chromium-headless-shell)");
    }
  }
  static std::string page(const std::string& hash) {
    return "file://" + (root_ / "web/index.html").string() + "#" + hash;
  }
  // A screenshot of the page at `hash` (the window's size).
  static cv::Mat screenshot(const std::string& hash, const std::string& name) {
    const fs::path png = root_ / (name + ".png");
    const CommandResult r = chromium(page(hash), {"--screenshot=" + png.string()});
    EXPECT_TRUE(fs::exists(png)) << r.err;
    const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
    EXPECT_EQ(image.size(), cv::Size(kWidth, kHeight)) << png;
    // A failed screenshot is the failure above; a black window keeps the caller's pixel reads in
    // bounds instead of crashing on an empty image.
    return image.size() == cv::Size(kWidth, kHeight)
               ? image
               : cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(0));
  }
  static augment::AugmentationRun run() { return testing_common::replayedRun(root_ / "run"); }
  // The recorded rope points of every state at a step of an augmentation (-1: its result).
  static std::vector<Eigen::Vector3d> ropeAt(int aug, int step) {
    const augment::AugmentationRun r = run();
    const augment::Example original =
        augment::loadExample(sourceDir() / "assets/examples/draped_engine.json");
    const augment::AugmentationResult& a = r.augmentations.at(aug);
    std::vector<Eigen::Vector3d> points;
    for (size_t s = 0; s < original.states.size(); ++s) {
      for (size_t i = 0; i < original.states[s].rope.size(); ++i) {
        points.push_back(
            step < 0 ? a.augmented.states[s].rope[i]
                     : a.trace.steps.at(step).X.apply(original.states[s].rope[i], r.centroid));
      }
    }
    return points;
  }
  static fs::path root_;
};
inline fs::path ExportWeb::root_;

}  // namespace export_web
