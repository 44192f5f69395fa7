// `augscope export-web` against `augscope render`: the page's rope pixels land where render's
// camera JSON projects the rope points, with the same preset camera and size; the URL hash's step
// and augmentation move the rope's pixels where the run says; two runs side by side show the same
// step, each where render draws it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "cli/export_web_browser.h"

namespace {

namespace fs = std::filesystem;
using namespace export_web;

TEST_F(ExportWeb, RopeLandsWhereRenderProjectsIt) {
  // render's mask shows where its rope is seen; its camera JSON projects the rope points.
  const fs::path mask_png = root_ / "render_mask.png", camera_json = root_ / "render_camera.json";
  const auto r = runAugscope({"render",        (root_ / "run").string(),
                              "--cache",       testCacheDir(),
                              "--layout",      "step",
                              "--aug",         "1",
                              "--step",        "12",
                              "--camera",      "engine",
                              "--size",        "1280x720",
                              "--no-robot",    "--no-original",
                              "--no-target",   "--no-workspace",
                              "--objectives",  "none",
                              "--out",         (root_ / "render.png").string(),
                              "--mask",        mask_png.string(),
                              "--camera-json", camera_json.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat render_mask = cv::imread(mask_png.string(), cv::IMREAD_UNCHANGED);
  const PinholeCamera camera = readCameraJson(camera_json);
  const cv::Mat image = screenshot("aug=1&step=12" + kRopeOnly, "projection");
  ASSERT_EQ(image.size(), cv::Size(kWidth, kHeight));
  const cv::Mat page_rope = ropeMask(image);
  const cv::Mat render_rope = render_mask == 100;  // FrameScene::kRopeId
  // render draws the grippers (kGripperId) over the rope's ends, the page here does not: those
  // pixels are left out of the comparison.
  const cv::Mat compared = render_mask != 101;

  // Every rope point render sees is rope in the page at the same pixel.
  int seen = 0;
  for (const Eigen::Vector3d& p : ropeAt(1, 12)) {
    const auto uv = camera.project(p);
    if (!uv) continue;
    const cv::Point px(static_cast<int>(std::lround(uv->x())),
                       static_cast<int>(std::lround(uv->y())));
    if (render_mask.at<uint16_t>(px) != 100) continue;  // hidden behind the engine
    ++seen;
    EXPECT_TRUE(page_rope.at<uint8_t>(px)) << "rope point at " << px << " is not rope in the page";
  }
  EXPECT_GE(seen, 30);
  // The two rope silhouettes agree best unshifted: the page's camera is render's, to the pixel.
  int best_dx = 99, best_dy = 99;
  double best = -1;
  for (int dy = -4; dy <= 4; ++dy) {
    for (int dx = -4; dx <= 4; ++dx) {
      const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
      cv::Mat moved;
      cv::warpAffine(page_rope, moved, shift, page_rope.size(), cv::INTER_NEAREST);
      const double inter = cv::countNonZero(moved & render_rope & compared);
      const double uni = cv::countNonZero((moved | render_rope) & compared);
      if (inter / uni > best) {
        best = inter / uni;
        best_dx = dx;
        best_dy = dy;
      }
    }
  }
  std::printf("rope silhouettes: best shift (%d, %d) px, IoU %.3f\n", best_dx, best_dy, best);
  EXPECT_LE(std::abs(best_dx), 1);
  EXPECT_LE(std::abs(best_dy), 1);
  EXPECT_GT(best, 0.85);
}

// The rope points of `a` far (> 20 px) from every point of `b`, as pixels.
std::vector<cv::Point> farFrom(const PinholeCamera& camera, const std::vector<Eigen::Vector3d>& a,
                               const std::vector<Eigen::Vector3d>& b) {
  std::vector<cv::Point> out;
  for (const Eigen::Vector3d& p : a) {
    const auto uv = camera.project(p);
    if (!uv) continue;
    bool far = true;
    for (const Eigen::Vector3d& q : b) {
      const auto uq = camera.project(q);
      if (uq && (*uq - *uv).norm() < 20) far = false;
    }
    if (far)
      out.emplace_back(static_cast<int>(std::lround(uv->x())),
                       static_cast<int>(std::lround(uv->y())));
  }
  return out;
}

TEST_F(ExportWeb, HashStepAndAugmentationMoveTheRope) {
  const auto r =
      runAugscope({"render", (root_ / "run").string(), "--cache", testCacheDir(), "--camera",
                   "engine", "--size", "1280x720", "--out", (root_ / "cam.png").string(),
                   "--camera-json", (root_ / "cam.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const PinholeCamera camera = readCameraJson(root_ / "cam.json");
  // Step 0 of aug 0, its result, and aug 2's result: where one has rope the other has none.
  const std::vector<std::pair<std::string, std::vector<Eigen::Vector3d>>> views = {
      {"aug=0&step=0", ropeAt(0, 0)},
      {"aug=0&step=result", ropeAt(0, -1)},
      {"aug=2&step=result", ropeAt(2, -1)}};
  std::vector<cv::Mat> masks;
  for (size_t i = 0; i < views.size(); ++i) {
    masks.push_back(ropeMask(screenshot(views[i].first + kRopeOnly, "hash" + std::to_string(i))));
  }
  for (size_t i = 0; i < views.size(); ++i) {
    for (size_t j = 0; j < views.size(); ++j) {
      if (i == j) continue;
      int rope_here = 0, checked = 0;
      for (const cv::Point& px : farFrom(camera, views[i].second, views[j].second)) {
        if (!masks[i].at<uint8_t>(px)) continue;  // hidden in view i
        ++checked;
        rope_here += masks[j].at<uint8_t>(px) != 0;
      }
      EXPECT_GE(checked, 5) << views[i].first << " vs " << views[j].first;
      EXPECT_EQ(rope_here, 0) << views[i].first << "'s rope pixels are rope in " << views[j].first;
    }
  }
}

TEST(ExportWebSideBySide, BothPanesShowTheSameStepOfTheirRun) {
  if (!fs::exists(chromiumBinary())) {
    AUGSCOPE_SKIP_UNLESS_CI(chromiumBinary().string() + " not found");
  }
  // The two solvers on the same example and seed, side by side.
  const fs::path root = testing_common::freshDir("export_web_pair");
  const std::string example = (sourceDir() / "assets/examples/draped_engine.json").string();
  for (const char* solver : {"contact", "paper"}) {
    const auto r = runAugscope({"augment", example, "-n", "2", "--seed", "0", "--solver", solver,
                                "--cache", testCacheDir(), "--out", (root / solver).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  auto r = runAugscope({"export-web", (root / "contact").string(), (root / "paper").string(),
                        "--cache", testCacheDir(), "--out", (root / "web").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string url =
      "file://" + (root / "web/index.html").string() + "#aug=1&step=30" + kRopeOnly;
  const CommandResult dom = chromium(url, {"--dump-dom"});
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  EXPECT_NE(dom.out.find("<pre id=\"errors\"></pre>"), std::string::npos);
  // Each pane's label names its solver, the step shown and its phase; the phases agree.
  std::smatch a, b;
  ASSERT_TRUE(std::regex_search(
      dom.out, a,
      std::regex("id=\"label-a\"[^>]*>[^<]*\\(contact solver\\)[^<]*step (\\d+) (\\w+)")))
      << dom.out.substr(0, 4000);
  ASSERT_TRUE(std::regex_search(
      dom.out, b,
      std::regex("id=\"label-b\"[^>]*>[^<]*\\(paper solver\\)[^<]*step (\\d+) (\\w+)")));
  EXPECT_EQ(a[1].str(), "30");
  EXPECT_EQ(a[2].str(), b[2].str()) << "the panes show different phases";
  const int step_b = std::stoi(b[1].str());
  std::printf("contact step 30 (%s) is paper step %d\n", a[2].str().c_str(), step_b);

  const fs::path png = root / "pair.png";
  chromium(url, {"--screenshot=" + png.string()});
  const cv::Mat rope = ropeMask(cv::imread(png.string(), cv::IMREAD_COLOR));
  ASSERT_EQ(rope.size(), cv::Size(kWidth, kHeight));
  const augment::Example original = augment::loadExample(example);
  int seen = 0, hits = 0;
  for (int pane = 0; pane < 2; ++pane) {
    // What render sees of this run's rope at this step, at one pane's size.
    const std::string solver = pane == 0 ? "contact" : "paper";
    const int step = pane == 0 ? 30 : step_b;
    const fs::path mask_png = root / (solver + "_mask.png"), cam = root / (solver + ".json");
    r = runAugscope({"render",
                     (root / solver).string(),
                     "--cache",
                     testCacheDir(),
                     "--aug",
                     "1",
                     "--step",
                     std::to_string(step),
                     "--camera",
                     "engine",
                     "--size",
                     "640x720",
                     "--no-robot",
                     "--objectives",
                     "none",
                     "--out",
                     (root / (solver + ".png")).string(),
                     "--mask",
                     mask_png.string(),
                     "--camera-json",
                     cam.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const cv::Mat mask = cv::imread(mask_png.string(), cv::IMREAD_UNCHANGED);
    const PinholeCamera camera = readCameraJson(cam);
    const augment::AugmentationRun run =
        augment::loadAugmentations(root / solver / "augmentations.json");
    const augment::RigidTransform& X = run.augmentations.at(1).trace.steps.at(step).X;
    for (const augment::State& state : original.states) {
      for (const Eigen::Vector3d& p : state.rope) {
        const auto uv = camera.project(X.apply(p, run.centroid));
        if (!uv || uv->x() > kWidth / 2 - 1) continue;
        const cv::Point px(static_cast<int>(std::lround(uv->x())),
                           static_cast<int>(std::lround(uv->y())));
        if (mask.at<uint16_t>(px) != 100) continue;  // hidden, or under a gripper
        ++seen;
        hits += rope.at<uint8_t>(px.y, pane * kWidth / 2 + px.x) != 0;
      }
    }
  }
  // Every rope point render sees is rope in its pane.
  EXPECT_GE(seen, 60);
  EXPECT_EQ(hits, seen);
  fs::remove_all(root);
}

}  // namespace
