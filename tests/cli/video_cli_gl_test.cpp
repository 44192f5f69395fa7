// `augscope video` end to end: the MP4 decodes with OpenCV with the expected frame count and size
// (one frame per step, in-betweens, the hold), each frame shows the rope where its step puts it,
// and bad inputs exit 2 and leave no file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "common/image_difference.h"
#include "common/rope_projection.h"
#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::differingFraction;
using testing_common::runAugscope;
using testing_common::sourceDir;

using testing_common::testCacheDir;

class VideoCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = testing_common::freshDir("video_cli");
    const auto r = runAugscope(
        {"augment", (sourceDir() / "assets/examples/hanging_free.json").string(), "-n", "2",
         "--seed", "5", "--cache", testCacheDir(), "--out", (root_ / "run").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const augment::AugmentationRun run =
        augment::loadAugmentations(root_ / "run/augmentations.json");
    for (const augment::AugmentationResult& a : run.augmentations) {
      steps_.push_back(static_cast<int>(a.trace.steps.size()));
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static testing_common::CommandResult video(std::vector<std::string> args) {
    args.insert(args.begin(), {"video", (root_ / "run").string(), "--cache", testCacheDir(),
                               "--size", "320x180", "--samples", "1"});
    return runAugscope(args);
  }
  static fs::path root_;
  static std::vector<int> steps_;
};
fs::path VideoCommand::root_;
std::vector<int> VideoCommand::steps_;

// Frames counted by decoding every one (the container's count can be an estimate).
int decodedFrames(const fs::path& file, cv::Size* size) {
  cv::VideoCapture in(file.string());
  if (!in.isOpened()) return -1;
  int n = 0;
  cv::Mat frame;
  while (in.read(frame)) {
    *size = frame.size();
    ++n;
  }
  return n;
}

TEST_F(VideoCommand, OneFramePerStepThenTheHold) {
  const fs::path file = root_ / "one.mp4";
  const auto r = video({"--aug", "1", "--fps", "10", "--hold", "0.5", "--out", file.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("frames"), std::string::npos) << "no progress bar: " << r.err;
  cv::Size size;
  EXPECT_EQ(decodedFrames(file, &size), steps_[1] + 5);
  EXPECT_EQ(size, cv::Size(320, 180));
}

// A frame holds the figure of its step: it is what `render` draws for that step with the same view
// (up to the codec), no other step's, and the rope's blue is where render's camera projects the
// step's rope points wherever render shows the rope.
TEST_F(VideoCommand, FramesShowTheRopeOfTheirStep) {
  const std::vector<std::string> view = {"--size",       "640x360",   "--camera",   "front",
                                         "--objectives", "none",      "--no-robot", "--no-original",
                                         "--no-target",  "--samples", "1"};
  const fs::path file = root_ / "content.mp4";
  std::vector<std::string> args = {"video",   (root_ / "run").string(),
                                   "--cache", testCacheDir(),
                                   "--aug",   "1",
                                   "--hold",  "0.1",
                                   "--fps",   "10",
                                   "--out",   file.string()};
  args.insert(args.end(), view.begin(), view.end());
  const auto v = runAugscope(args);
  ASSERT_EQ(v.exit_code, 0) << v.err;
  std::vector<cv::Mat> frames;
  cv::VideoCapture in(file.string());
  for (cv::Mat frame; in.read(frame);) frames.push_back(frame.clone());
  const int n = steps_[1];
  ASSERT_EQ(static_cast<int>(frames.size()), n + 1);

  const augment::AugmentationRun run = augment::loadAugmentations(root_ / "run/augmentations.json");
  const augment::Example original =
      augment::loadExample(sourceDir() / "assets/examples/hanging_free.json");
  const std::vector<int> steps = {0, n / 3, 2 * n / 3, n - 1};
  std::vector<cv::Mat> renders;
  for (const int step : steps) {
    SCOPED_TRACE("step " + std::to_string(step));
    const fs::path png = root_ / ("content_" + std::to_string(step) + ".png"),
                   mask_png = root_ / ("content_mask_" + std::to_string(step) + ".png"),
                   cam = root_ / "content_camera.json";
    std::vector<std::string> render = {"render",        (root_ / "run").string(),
                                       "--cache",       testCacheDir(),
                                       "--aug",         "1",
                                       "--step",        std::to_string(step),
                                       "--out",         png.string(),
                                       "--mask",        mask_png.string(),
                                       "--camera-json", cam.string()};
    render.insert(render.end(), view.begin(), view.end());
    const auto r = runAugscope(render);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    renders.push_back(cv::imread(png.string(), cv::IMREAD_COLOR));
    const cv::Mat& frame = frames[step];
    ASSERT_EQ(frame.size(), renders.back().size());

    cv::Mat gray;
    cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
    cv::Scalar mean, stddev;
    cv::meanStdDev(gray, mean, stddev);
    EXPECT_GT(stddev[0], 10) << "a blank frame";
    const double off = differingFraction(frame, renders.back(), 48);
    std::printf("step %d: %.4f of the frame's pixels differ from render's\n", step, off);
    EXPECT_LT(off, 0.01);

    // Where render shows the rope (its mask's rope id, not under a panel), the frame is blue.
    const cv::Mat mask = cv::imread(mask_png.string(), cv::IMREAD_UNCHANGED);
    const testing_common::PinholeCamera camera = testing_common::readCameraJson(cam);
    cv::Mat near_rope;
    cv::dilate(testing_common::ropeMask(frame), near_rope, cv::Mat::ones(3, 3, CV_8U));
    const augment::RigidTransform& X = run.augmentations.at(1).trace.steps.at(step).X;
    int seen = 0, blue = 0;
    for (const augment::State& state : original.states) {
      for (const Eigen::Vector3d& p : state.rope) {
        const auto uv = camera.project(X.apply(p, run.centroid));
        if (!uv) continue;
        const cv::Point px(static_cast<int>(std::lround(uv->x())),
                           static_cast<int>(std::lround(uv->y())));
        if (mask.at<uint16_t>(px) != 100 ||
            !testing_common::ropeBlue(renders.back().at<cv::Vec3b>(px)))
          continue;
        ++seen;
        blue += near_rope.at<uint8_t>(px) != 0;
      }
    }
    std::printf("step %d: %d of %d rope points render shows are blue in the frame\n", step, blue,
                seen);
    EXPECT_GE(seen, 20);
    EXPECT_GE(blue, seen * 9 / 10);
  }
  // Each frame is its own step's figure, not another's: the rope moves between them.
  for (size_t i = 0; i < steps.size(); ++i) {
    for (size_t j = 0; j < steps.size(); ++j) {
      if (i == j) continue;
      const double other = differingFraction(frames[steps[i]], renders[j], 48);
      std::printf("frame of step %d against render of step %d: %.4f differ\n", steps[i], steps[j],
                  other);
      EXPECT_GT(other, 2 * differingFraction(frames[steps[i]], renders[i], 48));
    }
  }
}

TEST_F(VideoCommand, InBetweensAndAllAugmentations) {
  const fs::path file = root_ / "all.mp4";
  const auto r = video({"--all", "--frames-per-step", "2", "--hold", "0.2", "--fps", "10",
                        "--orbit", "30", "--out", file.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  cv::Size size;
  EXPECT_EQ(decodedFrames(file, &size), 2 * (steps_[0] + steps_[1]) + 2 * 2);
}

TEST_F(VideoCommand, LengthSetsTheFramesPerStep) {
  const fs::path file = root_ / "length.mp4";
  // 3 frames per step exactly: length = (3 steps + hold) / fps.
  const double seconds = (3.0 * steps_[0] + 10) / 20;
  const auto r = video({"--aug", "0", "--fps", "20", "--hold", "0.5", "--length",
                        std::to_string(seconds + 0.01), "--out", file.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  cv::Size size;
  EXPECT_EQ(decodedFrames(file, &size), 3 * steps_[0] + 10);
}

TEST_F(VideoCommand, BadInputsExitTwoAndWriteNothing) {
  const fs::path file = root_ / "bad.mp4";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--aug", "9"}, "augmentations.json: has no augmentation 9 (it has 0..1)"},
      {{"--fps", "0"}, "--fps must be in [1, 240]"},
      {{"--frames-per-step", "0"}, "--frames-per-step must be in [1, 100]"},
      {{"--length", "0.1"}, "leaves fewer frames than the"},
      {{"--camera", "nowhere"}, "engine_bay.json: has no camera 'nowhere'"},
      {{}, "bad.avi: --out must be an .mp4 file"}};
  for (const auto& [args, message] : cases) {
    std::vector<std::string> a = args;
    const fs::path out = args.empty() ? root_ / "bad.avi" : file;
    a.insert(a.end(), {"--out", out.string()});
    const auto r = video(a);
    EXPECT_EQ(r.exit_code, 2) << message << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("augscope: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << message;
  }
  // No temporary files are left beside the output either.
  for (const auto& entry : fs::directory_iterator(root_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

}  // namespace
