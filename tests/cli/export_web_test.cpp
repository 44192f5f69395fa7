// `augscope export-web` end to end, in a real browser (Debian's chromium, headless, software
// WebGL): the exported folder loads from file:// without errors and draws the scene; the rope's
// pixels land where `augscope render --camera-json` projects the rope points, with the same
// preset camera and size; the URL hash's step and augmentation move the rope's pixels where the
// run says; a name with markup in it reaches the page as text; bad input exits 2 with one line and
// leaves no folder. Under CI=true a missing chromium fails the tests instead of skipping them.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "common/run_command.h"
#include "common/skip_unless_ci.h"

namespace {

namespace fs = std::filesystem;
using testing_common::CommandResult;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;
using testing_common::testCacheDir;

constexpr int kWidth = 1280, kHeight = 720;

fs::path chromiumBinary() {
  if (const char* env = std::getenv("AUGSCOPE_CHROMIUM")) return env;
  return "/usr/bin/chromium";
}

// Runs headless chromium on a page with the given extra arguments (--screenshot=..., --dump-dom),
// in a profile of its own (tests may run in parallel). Root needs --no-sandbox; software WebGL
// (SwiftShader) must be asked for since Chromium 137.
CommandResult chromium(const std::string& url, std::vector<std::string> args) {
  const fs::path profile = testing_common::freshDir("chromium_profile");
  std::vector<std::string> all = {
      "--headless",
      "--no-sandbox",
      "--enable-unsafe-swiftshader",
      "--use-angle=swiftshader",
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

bool blue(const cv::Vec3b& bgr) {
  return bgr[0] > bgr[2] + 60 && bgr[0] > bgr[1] + 60;
}

// The rope's pixels of a screenshot (the rope's blues; nothing else in the scene is blue).
cv::Mat ropeMask(const cv::Mat& bgr) {
  cv::Mat mask(bgr.size(), CV_8U, cv::Scalar(0));
  for (int v = 0; v < bgr.rows; ++v) {
    for (int u = 0; u < bgr.cols; ++u) mask.at<uint8_t>(v, u) = blue(bgr.at<cv::Vec3b>(v, u));
  }
  return mask;
}

struct PinholeCamera {
  Eigen::Matrix3d K;
  Eigen::Matrix4d X_CW;
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p_C = (X_CW * p_W.homogeneous()).head<3>();
    if (p_C.z() <= 0.01) return std::nullopt;
    const Eigen::Vector3d uv = K * (p_C / p_C.z());
    if (uv.x() < 0 || uv.y() < 0 || uv.x() > kWidth - 1 || uv.y() > kHeight - 1)
      return std::nullopt;
    return uv.head<2>();
  }
};

PinholeCamera readCamera(const fs::path& file) {
  const nlohmann::json cam = nlohmann::json::parse(slurp(file));
  PinholeCamera c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.K(i, j) = cam["K"][i][j];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) c.X_CW(i, j) = cam["X_CW"][i][j];
  return c;
}

// Everything but the rope and the scene hidden, panels off (the canvas fills the window).
const std::string kRopeOnly =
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
      AUGSCOPE_SKIP_UNLESS_CI(chromiumBinary().string() +
                              " not found (scripts/install_deps.sh installs Debian's chromium)");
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
    return cv::imread(png.string(), cv::IMREAD_COLOR);
  }
  static augment::AugmentationRun run() {
    return augment::loadAugmentations(root_ / "run/augmentations.json");
  }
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
fs::path ExportWeb::root_;

TEST_F(ExportWeb, WritesAPortableFolder) {
  const std::vector<std::string> files = testing_common::filesIn(root_ / "web");
  EXPECT_EQ(files, (std::vector<std::string>{"OrbitControls.js", "app.js", "data.js", "index.html",
                                             "style.css", "three.min.js"}));
  const std::string html = slurp(root_ / "web/index.html");
  // Nothing from the network: every script and style is a file beside the page.
  EXPECT_EQ(html.find("http"), std::string::npos);
  const std::regex link("(src|href)=\"([^\"]+)\"");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator();
       ++it, ++links) {
    EXPECT_TRUE(fs::is_regular_file(root_ / "web" / (*it)[2].str())) << (*it)[2].str();
  }
  EXPECT_EQ(links, 5);
}

TEST_F(ExportWeb, PageLoadsWithoutErrorsAndDrawsTheScene) {
  const CommandResult dom = chromium(page("aug=0&step=3"), {"--dump-dom"});
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  // The page's error box (every error event and console.error) stays empty.
  EXPECT_NE(dom.out.find("<pre id=\"errors\"></pre>"), std::string::npos)
      << dom.out.substr(dom.out.find("id=\"errors\""), 400);
  EXPECT_EQ(dom.err.find("Uncaught"), std::string::npos) << dom.err;
  std::smatch ms;
  ASSERT_TRUE(std::regex_search(dom.out, ms, std::regex("data-first-frame-ms=\"([0-9.]+)\"")))
      << "no first frame";
  std::printf("first frame after %s ms\n", ms[1].str().c_str());
  EXPECT_NE(dom.out.find("step 3/"), std::string::npos);
  EXPECT_NE(dom.out.find("draped"), std::string::npos);  // the example's name in the title

  const cv::Mat image = screenshot("aug=0&step=3", "loads");
  ASSERT_EQ(image.size(), cv::Size(kWidth, kHeight));
  // Not blank: the scene's colours cover a good part of the white background, the rope is there.
  int drawn = 0;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const cv::Vec3b p = image.at<cv::Vec3b>(v, u);
      drawn += p[0] < 235 || p[1] < 235 || p[2] < 235;
    }
  }
  EXPECT_GT(drawn, kWidth * kHeight / 5);
  EXPECT_GT(cv::countNonZero(ropeMask(image)), 1000);
}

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
  const PinholeCamera camera = readCamera(camera_json);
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
  const PinholeCamera camera = readCamera(root_ / "cam.json");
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

// Pixels within `tolerance` of an RGB colour (arrows are drawn unlit, in their group's colour).
int countColor(const cv::Mat& bgr, const cv::Vec3i& rgb, int tolerance = 12) {
  int n = 0;
  for (int v = 0; v < bgr.rows; ++v) {
    for (int u = 0; u < bgr.cols; ++u) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      n += std::abs(p[2] - rgb[0]) <= tolerance && std::abs(p[1] - rgb[1]) <= tolerance &&
           std::abs(p[0] - rgb[2]) <= tolerance;
    }
  }
  return n;
}

TEST_F(ExportWeb, ArrowToggleShowsAndHidesItsGroup) {
  // The step of aug 0 with the most occupancy attract contributions (lost contact: #d62728).
  const augment::AugmentationRun r = run();
  const auto& steps = r.augmentations.at(0).trace.steps;
  int best = 0, most = -1;
  for (size_t k = 0; k < steps.size(); ++k) {
    int n = 0;
    for (const auto& c : steps[k].contributions) n += c.kind == augment::ContributionKind::kAttract;
    if (n > most) {
      most = n;
      best = static_cast<int>(k);
    }
  }
  ASSERT_GE(most, 3) << "no step with occupancy arrows";
  const std::string at = "aug=0&step=" + std::to_string(best);
  const std::string others =
      "target,bbox,valid,delta_min_distance,robot,total,original,target_ghost,robot_model,"
      "workspace,contacts,penetrations&camera=engine&ui=0";
  const cv::Vec3i occupancy{0xd6, 0x27, 0x28}, total{0x11, 0x11, 0x11};
  const cv::Mat on = screenshot(at + "&hide=" + others, "arrows_on");
  const cv::Mat off = screenshot(at + "&hide=occupancy," + others, "arrows_off");
  std::printf("occupancy-red pixels: %d shown, %d hidden\n", countColor(on, occupancy),
              countColor(off, occupancy));
  EXPECT_GT(countColor(on, occupancy), 300);
  EXPECT_LT(countColor(off, occupancy), 20);
  // The rope is drawn the same either way; the total's black arrows are hidden in both.
  EXPECT_GT(cv::countNonZero(ropeMask(off)), 1000);
  EXPECT_LT(countColor(on, total, 8), 20);
}

TEST_F(ExportWeb, HashRestoresTheSameView) {
  // The page writes its whole state into the hash; loading that link draws the same pixels.
  const CommandResult dom = chromium(page("aug=2&step=7&hide=bbox&camera=front"), {"--dump-dom"});
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom.out, m, std::regex("data-hash=\"#([^\"]+)\"")));
  const std::string link = std::regex_replace(m[1].str(), std::regex("&amp;"), "&");
  EXPECT_EQ(link, "run=0&aug=2&step=7&hide=bbox&camera=front&robot=-1");
  const cv::Mat a = screenshot("aug=2&step=7&hide=bbox&camera=front", "hash_a");
  const cv::Mat b = screenshot(link, "hash_b");
  ASSERT_EQ(a.size(), b.size());
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  double worst = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  // Headless Chromium's software renderer is deterministic: byte for byte.
  EXPECT_EQ(worst, 0);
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
    const PinholeCamera camera = readCamera(cam);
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

TEST(ExportWebEscaping, MarkupInANameReachesThePageAsText) {
  if (!fs::exists(chromiumBinary())) {
    AUGSCOPE_SKIP_UNLESS_CI(chromiumBinary().string() + " not found");
  }
  const fs::path root = testing_common::freshDir("export_web_escape");
  nlohmann::json recording =
      nlohmann::json::parse(slurp(sourceDir() / "assets/examples/draped_engine.json"));
  const std::string hostile =
      "</script><img src=x onerror=\"document.title='pwned'\">\"' <b>bold</b>";
  recording["name"] = hostile;
  recording["scene"] = (sourceDir() / "scenes/engine_bay.json").string();
  std::ofstream(root / "hostile.json") << recording.dump();
  auto r = runAugscope({"augment", (root / "hostile.json").string(), "-n", "1", "--seed", "1",
                        "--cache", testCacheDir(), "--out", (root / "run").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runAugscope({"export-web", (root / "run").string(), "--cache", testCacheDir(), "--out",
                   (root / "web").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(root / "web/data.js").find("</script"), std::string::npos);

  const CommandResult dom =
      chromium("file://" + (root / "web/index.html").string() + "#aug=0", {"--dump-dom"});
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  // The name is the title's text, escaped by the serializer, and made no element.
  EXPECT_NE(dom.out.find("<div id=\"title\">&lt;/script&gt;&lt;img src=x "
                         "onerror=\"document.title='pwned'\"&gt;\"' &lt;b&gt;bold&lt;/b&gt; "),
            std::string::npos)
      << dom.out.substr(0, 3000);
  EXPECT_EQ(dom.out.find("<img"), std::string::npos);
  EXPECT_EQ(dom.out.find("<b>"), std::string::npos);
  EXPECT_EQ(dom.out.find("pwned</title>"), std::string::npos);
  EXPECT_NE(dom.out.find("<pre id=\"errors\"></pre>"), std::string::npos);
  fs::remove_all(root);
}

TEST(ExportWebInput, MissingOrCorruptRunExits2WithOneLineAndNoFolder) {
  const fs::path root = testing_common::freshDir("export_web_bad");
  const fs::path out = root / "web";
  auto r = runAugscope({"export-web", (root / "nothing").string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(testing_common::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("nothing"), std::string::npos) << r.err;
  fs::create_directories(root / "corrupt");
  std::ofstream(root / "corrupt/augmentations.json") << "{\"format\": \"augscope.augmentations\", ";
  r = runAugscope({"export-web", (root / "corrupt").string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(testing_common::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("augmentations.json"), std::string::npos) << r.err;
  // Nothing written: no output folder, no stage left beside it.
  EXPECT_EQ(testing_common::filesIn(root), (std::vector<std::string>{"corrupt"}));
  fs::remove_all(root);
}

}  // namespace
