// `augscope render` end to end on a small run of the bundled draped-over-engine recording: each
// layout renders, the rope lands on the pixel the written camera projects it to (mask and depth
// agree), panels hold their own objective's colour, rejected augmentations are framed, the output
// is byte-identical between runs, and bad inputs exit 2 with one line and write nothing.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "common/image_difference.h"
#include "common/run_command.h"
#include "common/scene_copy.h"
#include "render/image_io.h"
#include "replayed_run.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

using testing_common::testCacheDir;

// One run shared by the tests of this process: 4 augmentations with traces, seed 3.
class RenderCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = testing_common::freshDir("render_cli");
    const auto r = runAugscope(
        {"augment", (sourceDir() / "assets/examples/draped_engine.json").string(), "-n", "4",
         "--seed", "3", "--cache", testCacheDir(), "--out", (root_ / "run").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static testing_common::CommandResult render(std::vector<std::string> args) {
    args.insert(args.begin(), {"render", (root_ / "run").string(), "--cache", testCacheDir()});
    return runAugscope(args);
  }
  static fs::path out(const std::string& name) { return root_ / name; }
  static fs::path root_;
};
fs::path RenderCommand::root_;

cv::Mat readBgra(const fs::path& p) {
  cv::Mat m = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
  if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2BGRA);
  return m;
}

TEST_F(RenderCommand, StepPutsTheRopeWhereTheWrittenCameraProjectsIt) {
  const auto r =
      render({"--layout", "step", "--aug", "1", "--step", "12", "--no-robot", "--objectives",
              "none", "--out", out("step.png").string(), "--depth", out("depth.tiff").string(),
              "--mask", out("mask.png").string(), "--camera-json", out("camera.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat image = readBgra(out("step.png"));
  const cv::Mat depth = cv::imread(out("depth.tiff").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat mask = cv::imread(out("mask.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.size(), cv::Size(1280, 720));
  ASSERT_EQ(depth.type(), CV_32F);
  ASSERT_EQ(mask.type(), CV_16U);

  // The step's rope, moved by the trace's transform, projected with the written camera.
  const nlohmann::json cam = nlohmann::json::parse(slurp(out("camera.json")));
  Eigen::Matrix3d K;
  Eigen::Matrix4d X_CW;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) K(i, j) = cam["K"][i][j];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) X_CW(i, j) = cam["X_CW"][i][j];
  const augment::AugmentationRun run = augment::loadAugmentations(out("run/augmentations.json"));
  const augment::Example original =
      augment::loadExample(sourceDir() / "assets/examples/draped_engine.json");
  const augment::RigidTransform& X = run.augmentations.at(1).trace.steps.at(12).X;
  int seen = 0;
  for (const augment::State& state : original.states) {
    for (int i = 2; i < 23; i += 4) {
      const Eigen::Vector3d p_W = X.apply(state.rope[i], run.centroid);
      const Eigen::Vector3d p_C = (X_CW * p_W.homogeneous()).head<3>();
      const Eigen::Vector3d uv = K * (p_C / p_C.z());
      const int u = static_cast<int>(std::lround(uv.x())),
                v = static_cast<int>(std::lround(uv.y()));
      if (u < 0 || v < 0 || u >= 1280 || v >= 720) continue;
      const float d = depth.at<float>(v, u);
      if (mask.at<uint16_t>(v, u) == 100) {  // FrameScene::kRopeId: the rope is seen there
        ++seen;
        // Depth: the tube's front surface, in front of the centre line by about its radius (up to
        // r / sin of the angle between ray and rope for oblique views: 3 cm is 20 degrees).
        EXPECT_LT(d, p_C.z() - 0.005) << "point " << i;
        EXPECT_GT(d, p_C.z() - 0.03) << "point " << i;
        const cv::Vec4b c = image.at<cv::Vec4b>(v, u);
        EXPECT_GT(c[0], c[2] + 40) << "rope pixel is not blue: " << c;
      } else {
        // Hidden: something nearer covers it.
        EXPECT_GT(d, 0.0f);
        EXPECT_LT(d, p_C.z()) << "point " << i << " neither seen nor covered";
      }
    }
  }
  EXPECT_GE(seen, 6);
  // The environment meshes have ids 1..n in the mask, then rope 100 and grippers 101 (arrows and
  // ghosts are annotations, not in the mask).
  double lo = 0, hi = 0;
  cv::minMaxLoc(mask, &lo, &hi);
  EXPECT_EQ(lo, 0);
  EXPECT_EQ(hi, 101);
  EXPECT_GT(cv::countNonZero(mask == 1), 1000);  // the platform
}

TEST_F(RenderCommand, PngRecordsItsProvenance) {
  ASSERT_EQ(render({"--aug", "2", "--step", "first", "--out", out("prov.png").string()}).exit_code,
            0);
  const render::Provenance p = render::readPngText(out("prov.png"));
  EXPECT_EQ(p.at("example"), "draped_engine");
  EXPECT_EQ(p.at("seed"), "3");
  EXPECT_EQ(p.at("augmentation"), "2");
  EXPECT_EQ(p.at("step"), "0");
  EXPECT_EQ(p.at("layout"), "step");
  EXPECT_EQ(p.at("camera"), "engine");
  EXPECT_NE(p.at("Software").find("augscope"), std::string::npos);
  EXPECT_NE(p.at("scene").find("engine_bay.json"), std::string::npos);
}

TEST_F(RenderCommand, IdenticalCommandsGiveIdenticalBytes) {
  for (const char* name : {"same_a.png", "same_b.png"}) {
    ASSERT_EQ(render({"--layout", "objectives", "--aug", "0", "--step", "20", "--size", "320x180",
                      "--out", out(name).string()})
                  .exit_code,
              0);
  }
  EXPECT_EQ(slurp(out("same_a.png")), slurp(out("same_b.png")));
}

TEST_F(RenderCommand, ObjectivesPanelsShowOnlyTheirOwnArrows) {
  // Find a descent step with occupancy contributions.
  const augment::AugmentationRun run = testing_common::replayedRun(out("run"));
  int aug = -1, step = -1;
  for (const augment::AugmentationResult& a : run.augmentations) {
    for (const augment::TraceStep& s : a.trace.steps) {
      int n = 0;
      for (const augment::PointContribution& c : s.contributions) {
        n += c.kind == augment::ContributionKind::kAttract;
      }
      if (s.phase == augment::TracePhase::kDescent && n >= 5) {
        aug = a.index;
        step = s.iteration;
        break;
      }
    }
    if (aug >= 0) break;
  }
  ASSERT_GE(aug, 0) << "no descent step with attracting points in the run";
  const auto r = render({"--layout", "objectives", "--aug", std::to_string(aug), "--step",
                         std::to_string(step), "--size", "640x360", "--sdf-slice", "off", "--out",
                         out("objectives.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat image = readBgra(out("objectives.png"));
  // 7 panels (target, bbox, valid, occupancy, delta min dist, robot, total) and the plot: 4 x 2
  // tiles of 640 x 360 with 2-pixel gaps below a 31-pixel title band (overlay scale 0.6).
  ASSERT_EQ(image.size(), cv::Size(4 * 640 + 3 * 2, 31 + 2 * 360 + 2));
  auto tile = [](int i) { return cv::Rect((i % 4) * 642, 31 + (i / 4) * 362, 640, 360); };
  const cv::Vec3i attract(0xd6, 0x27, 0x28);  // occupancy red, lit: compare loosely
  const int in_occupancy = testing_common::countColor(image(tile(3)), attract, 40);
  EXPECT_GT(in_occupancy, 30);
  // No occupancy-red arrows in the target and bbox panels (the environment is brown, not red).
  EXPECT_LT(testing_common::countColor(image(tile(0)), attract, 40), in_occupancy / 10 + 5);
  EXPECT_LT(testing_common::countColor(image(tile(1)), attract, 40), in_occupancy / 10 + 5);
  // The total panel has its black arrows.
  EXPECT_GT(testing_common::countColor(image(tile(6)), cv::Vec3i(0x11, 0x11, 0x11), 25), 20);
}

TEST_F(RenderCommand, ProgressPutsTheStepsSideBySide) {
  const auto r = render({"--layout", "progress", "--aug", "0", "--steps", "0,middle,-1", "--size",
                         "480x270", "--out", out("progress.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat image = readBgra(out("progress.png"));
  // Overlay scale 0.6: gaps max(2, 2.4) = 2 pixels, title band 31 pixels.
  EXPECT_EQ(image.size(), cv::Size(3 * 480 + 2 * 2, 31 + 270));
  EXPECT_EQ(render::readPngText(out("progress.png")).at("step").find("0,"), 0u);
}

TEST_F(RenderCommand, SheetFramesRejectedAugmentationsRed) {
  const auto r =
      render({"--layout", "sheet", "--size", "480x270", "--out", out("sheet.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat image = readBgra(out("sheet.png"));
  // Original + 4 augmentations: 3 x 2 tiles.
  ASSERT_EQ(image.size(), cv::Size(3 * 480 + 2 * 2, 31 + 2 * 270 + 2));
  const augment::AugmentationRun run = augment::loadAugmentations(out("run/augmentations.json"));
  for (int i = 0; i < 4; ++i) {
    const int t = i + 1;
    const cv::Vec4b corner =
        image.at<cv::Vec4b>(31 + (t / 3) * 272 + 135, (t % 3) * 482 + 1);  // left edge, middle
    const bool red = corner[2] > 180 && corner[1] < 80 && corner[0] < 80;
    EXPECT_EQ(red, !run.augmentations[i].accepted()) << "augmentation " << i << " " << corner;
  }
}

// True where a tile's left edge, half way down, is the red frame of a rejected augmentation.
bool framedRed(const cv::Mat& image, int top, int left, int tile_height) {
  const cv::Vec4b c = image.at<cv::Vec4b>(top + tile_height / 2, left + 1);
  return c[2] > 180 && c[1] < 80 && c[0] < 80;
}

TEST_F(RenderCommand, CompareShowsTheSameDrawsOfEachRunInOneColumn) {
  ASSERT_EQ(runAugscope({"augment", (sourceDir() / "assets/examples/draped_engine.json").string(),
                         "-n", "4", "--seed", "3", "--solver", "paper", "--no-trace", "--cache",
                         testCacheDir(), "--out", out("paper").string()})
                .exit_code,
            0);
  const auto r = render({"--layout", "compare", "--with", out("paper").string(), "--contacts",
                         "--size", "320x180", "--out", out("compare.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat image = readBgra(out("compare.png"));
  // 2 runs x (original + 4) tiles: one band of 5 columns and 2 rows; gaps 2, title 31.
  ASSERT_EQ(image.size(), cv::Size(5 * 320 + 4 * 2, 31 + 2 * 180 + 2));
  const augment::AugmentationRun runs[2] = {
      augment::loadAugmentations(out("run/augmentations.json")),
      augment::loadAugmentations(out("paper/augmentations.json"))};
  int rejected = 0;
  for (int k = 0; k < 2; ++k) {
    for (int column = 0; column < 5; ++column) {
      const int top = 31 + k * 182, left = column * 322;
      const bool red = framedRed(image, top, left, 180);
      if (column == 0) {
        EXPECT_FALSE(red) << "the original of run " << k;
        continue;
      }
      const augment::AugmentationResult& a = runs[k].augmentations[column - 1];
      EXPECT_EQ(a.seed, runs[0].augmentations[column - 1].seed);  // the same draw in a column
      EXPECT_EQ(red, !a.accepted()) << "run " << k << " augmentation " << column - 1;
      rejected += !a.accepted();
    }
  }
  EXPECT_GE(rejected, 2);  // the paper solver loses the drape: both kinds of tile are checked
  EXPECT_NE(render::readPngText(out("compare.png")).at("compare").find("paper"), std::string::npos);

  // Refused: another seed, another example, --with without compare, compare without --with, and
  // a gallery folder.
  ASSERT_EQ(runAugscope({"augment", (sourceDir() / "assets/examples/draped_engine.json").string(),
                         "-n", "2", "--seed", "4", "--no-trace", "--cache", testCacheDir(), "--out",
                         out("seed4").string()})
                .exit_code,
            0);
  ASSERT_EQ(runAugscope({"augment", (sourceDir() / "assets/examples/hanging_free.json").string(),
                         "-n", "2", "--seed", "3", "--no-trace", "--cache", testCacheDir(), "--out",
                         out("hanging").string()})
                .exit_code,
            0);
  const fs::path target = out("bad_compare.png");
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{"--layout", "compare", "--with", out("seed4").string()}, "has seed 4, not 3"},
      {{"--layout", "compare", "--with", out("hanging").string()}, "is of example 'hanging_free'"},
      {{"--with", out("paper").string()}, "--with is for --layout compare"},
      {{"--layout", "compare"}, "needs the runs to compare"},
  };
  for (auto [args, message] : bad) {
    args.insert(args.end(), {"--out", target.string()});
    const auto refused = render(args);
    EXPECT_EQ(refused.exit_code, 2) << message;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    EXPECT_NE(refused.err.find(message), std::string::npos) << refused.err;
    EXPECT_FALSE(fs::exists(target)) << message;
  }
  const auto gallery = render({"--layout", "compare", "--with", out("paper").string(), "--out",
                               out("compare_gallery").string()});
  EXPECT_EQ(gallery.exit_code, 2);
  EXPECT_FALSE(fs::exists(out("compare_gallery")));
}

TEST_F(RenderCommand, ScaleAndTransparency) {
  const auto r = render({"--size", "320x180", "--scale", "2", "--transparent", "--no-workspace",
                         "--camera", "top", "--out", out("scaled.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat image = readBgra(out("scaled.png"));
  ASSERT_EQ(image.size(), cv::Size(640, 360));
  // The top view sees the platform in the middle; corners beyond it are empty and transparent.
  EXPECT_EQ(image.at<cv::Vec4b>(359, 0)[3], 0);
  EXPECT_EQ(image.at<cv::Vec4b>(180, 320)[3], 255);
}

// The inset replaces the bottom-left corner with a parallel view that shows the rope (its blues),
// and leaves the rest of the figure as it was.
TEST_F(RenderCommand, InsetShowsTheRopeInItsCornerOnly) {
  const fs::path plain = out("no_inset.png"), with = out("inset.png");
  for (const auto& [path, extra] : {std::pair{plain, std::vector<std::string>{}},
                                    std::pair{with, std::vector<std::string>{"--inset", "top"}}}) {
    std::vector<std::string> args = {"--aug",  "1",       "--step", "last",
                                     "--size", "640x360", "--out",  path.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = render(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const cv::Mat a = readBgra(plain), b = readBgra(with);
  ASSERT_EQ(a.size(), b.size());
  // What changed: a box in the bottom-left corner, 30 % of each side (drawOrthographicInset).
  int min_u = a.cols, max_u = -1, min_v = a.rows, max_v = -1;
  for (int v = 0; v < a.rows; ++v) {
    for (int u = 0; u < a.cols; ++u) {
      if (a.at<cv::Vec4b>(v, u) == b.at<cv::Vec4b>(v, u)) continue;
      min_u = std::min(min_u, u);
      max_u = std::max(max_u, u);
      min_v = std::min(min_v, v);
      max_v = std::max(max_v, v);
    }
  }
  ASSERT_GE(max_u, 0) << "the inset changed nothing";
  EXPECT_LT(max_u, 0.32 * a.cols);
  EXPECT_GT(min_v, 0.68 * a.rows);
  EXPECT_GT(max_u - min_u, 0.28 * a.cols);
  EXPECT_GT(max_v - min_v, 0.28 * a.rows);
  const cv::Rect box(min_u, min_v, max_u - min_u + 1, max_v - min_v + 1);
  // The rope's colours (the first state's dark blue to the last's light blue) inside the box.
  int rope = 0;
  const cv::Mat inset = b(box);
  for (int v = 0; v < inset.rows; ++v) {
    for (int u = 0; u < inset.cols; ++u) {
      const cv::Vec4b p = inset.at<cv::Vec4b>(v, u);
      rope += p[0] > 120 && p[0] > p[2] + 60 && p[0] > p[1] + 30;  // blue-dominant
    }
  }
  EXPECT_GE(rope, 100);  // a 10 mm rope at about 1.4 px/cm: a few hundred pixels
}

TEST_F(RenderCommand, BadInputsExitTwoAndWriteNothing) {
  const fs::path target = out("bad.png");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--layout", "poster"}, "--layout is 'poster', expected step, objectives,"},
      {{"--step", "100000"}, "step 100000 is out of range: augmentation 0 has steps 0.."},
      {{"--step", "halfway"}, "step 'halfway' is not a number, first, middle, last or peak"},
      {{"--aug", "17"}, "augmentations.json: has no augmentation 17 (it has 0.."},
      {{"--camera", "drone"}, "engine_bay.json: has no camera 'drone'"},
      {{"--layout", "sheet", "--depth", out("bad_depth.tiff").string()},
       "--depth and --mask need --layout step (one view)"},
      {{"--objectives", "occupancy,friction"}, "--objectives names 'friction', expected target,"},
      {{"--sdf-slice", "w=3"}, "--sdf-slice is 'w=3', expected off, auto, or AXIS=OFFSET"},
      {{"--size", "12x"}, "--size is '12x', expected WxH such as 1280x720"},
      {{"--example", (sourceDir() / "assets/examples/hanging_free.json").string()},
       "hanging_free.json: is example 'hanging_free', but "},
      {{"--arrow-scale", "absolute:-2"}, "--arrow-scale is 'absolute:-2', expected auto or"},
      {{"--inset", "diagonal"}, "--inset is 'diagonal', expected off, auto, top, side or front"},
      {{"--layout", "sheet", "--inset", "top"}, "--inset is for the step and objectives layouts"},
  };
  for (const auto& [option, message] : cases) {
    std::vector<std::string> args = option;
    args.insert(args.end(), {"--out", target.string()});
    const auto r = render(args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << " " << args[1] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("augscope: error: " + message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(target)) << args[0];
  }
  // Not a .png; a missing run; a corrupt run; a run without a trace.
  const auto jpg = render({"--out", out("bad.jpg").string()});
  EXPECT_EQ(jpg.exit_code, 2);
  EXPECT_NE(jpg.err.find("bad.jpg: --out must be a .png file or a gallery folder"),
            std::string::npos)
      << jpg.err;
  const auto missing = runAugscope({"render", out("missing").string(), "--out", target.string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("missing: does not exist"), std::string::npos) << missing.err;
  fs::create_directories(out("corrupt"));
  std::ofstream(out("corrupt/augmentations.json")) << "{\"format\": \"augscope.augmentations\",";
  const auto corrupt = runAugscope({"render", out("corrupt").string(), "--out", target.string()});
  EXPECT_EQ(corrupt.exit_code, 2);
  EXPECT_NE(corrupt.err.find("augmentations.json"), std::string::npos) << corrupt.err;
  ASSERT_EQ(
      runAugscope({"augment", (sourceDir() / "assets/examples/hanging_free.json").string(), "-n",
                   "1", "--no-trace", "--cache", testCacheDir(), "--out", out("untraced").string()})
          .exit_code,
      0);
  const auto untraced = runAugscope(
      {"render", out("untraced").string(), "--cache", testCacheDir(), "--out", target.string()});
  EXPECT_EQ(untraced.exit_code, 2);
  EXPECT_NE(untraced.err.find("no trace"), std::string::npos) << untraced.err;
  EXPECT_FALSE(fs::exists(target));
  // A scene other than the run's (its workspace differs): the arrows would land on wrong points.
  const fs::path other = testing_common::writeSceneCopy(
      out("other_scene"), [](nlohmann::json& s) { s["workspace"]["max"][2] = 0.9; });
  const auto wrong_scene = render({"--scene", other.string(), "--out", target.string()});
  EXPECT_EQ(wrong_scene.exit_code, 2);
  EXPECT_NE(wrong_scene.err.find("is not the scene"), std::string::npos) << wrong_scene.err;
  EXPECT_FALSE(fs::exists(target));
  // The sheet needs no trace.
  EXPECT_EQ(runAugscope({"render", out("untraced").string(), "--cache", testCacheDir(), "--layout",
                         "sheet", "--out", target.string()})
                .exit_code,
            0);
}

}  // namespace
