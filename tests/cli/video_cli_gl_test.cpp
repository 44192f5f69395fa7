// `augscope video` end to end: the MP4 decodes with OpenCV with the expected frame count and size
// (one frame per step, in-betweens, the hold), and bad inputs exit 2 and leave no file.
#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include "augment/augmentation_io.h"
#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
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
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--aug", "9"},
                                             {"--fps", "0"},
                                             {"--frames-per-step", "0"},
                                             {"--length", "0.1"},
                                             {"--camera", "nowhere"}}) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", file.string()});
    const auto r = video(a);
    EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
    EXPECT_FALSE(fs::exists(file)) << args[0];
  }
  EXPECT_EQ(video({"--out", (root_ / "bad.avi").string()}).exit_code, 2);
  EXPECT_FALSE(fs::exists(root_ / "bad.avi"));
  // No temporary files are left beside the output either.
  for (const auto& entry : fs::directory_iterator(root_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

}  // namespace
