// The encoder thread (render/video_queue.h): frames arrive in order and complete, a held frame may
// be pushed many times, an encoder error reaches the caller, and an abandoned queue leaves no file.
#include "render/video_queue.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/videoio.hpp>

#include "common/run_command.h"

namespace render {
namespace {
namespace fs = std::filesystem;

// Under one fresh folder per process (a pid-named folder could be a stale one holding files).
fs::path tempDir(const std::string& name) {
  static const fs::path root = testing_common::freshDir("video_queue_test");
  const fs::path dir = root / name;
  fs::create_directories(dir);
  return dir;
}

// Frame i is grey level 10 + 9 i: far enough apart that lossy coding keeps them apart.
cv::Mat numbered(int i) {
  return cv::Mat(64, 96, CV_8UC4, cv::Scalar::all(10 + 9 * i));
}

int numberOf(const cv::Mat& frame) {
  return static_cast<int>(std::lround((cv::mean(frame)[1] - 10) / 9));
}

TEST(VideoQueue, WritesEveryFrameInOrderIncludingHeldOnes) {
  const fs::path path = tempDir("order") / "clip.mp4";
  {
    VideoWriter writer(path, 30, cv::Size(96, 64));
    VideoQueue queue(writer, 2);  // smaller than the run of frames, so the renderer must wait
    for (int i = 0; i < 20; ++i) queue.push(numbered(i));
    const cv::Mat held = numbered(20);
    for (int h = 0; h < 5; ++h) queue.push(held);
    queue.close();
    EXPECT_EQ(writer.frames(), 25);
    EXPECT_GE(queue.encodeSeconds(), 0.0);
  }
  cv::VideoCapture capture(path.string());
  ASSERT_TRUE(capture.isOpened());
  std::vector<int> seen;
  cv::Mat frame;
  while (capture.read(frame)) seen.push_back(numberOf(frame));
  std::vector<int> expected;
  for (int i = 0; i < 20; ++i) expected.push_back(i);
  for (int h = 0; h < 5; ++h) expected.push_back(20);
  EXPECT_EQ(seen, expected);
}

TEST(VideoQueue, AnEncoderErrorReachesTheCaller) {
  const fs::path dir = tempDir("error");
  VideoWriter writer(dir / "clip.mp4", 30, cv::Size(96, 64));
  VideoQueue queue(writer, 2);
  queue.push(numbered(0));
  queue.push(cv::Mat(64, 98, CV_8UC4, cv::Scalar::all(0)));  // the wrong size: write() throws
  // The error surfaces at a later push or at close, whichever comes after the encoder met it.
  bool thrown = false;
  try {
    for (int i = 0; i < 50; ++i) queue.push(numbered(1));
    queue.close();
  } catch (const std::invalid_argument& e) {
    thrown = true;
    EXPECT_NE(std::string(e.what()).find("96x64"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(thrown);
}

TEST(VideoQueue, AnAbandonedQueueLeavesNoVideo) {
  const fs::path dir = tempDir("abandoned");
  {
    VideoWriter writer(dir / "clip.mp4", 30, cv::Size(96, 64));
    VideoQueue queue(writer, 3);
    for (int i = 0; i < 6; ++i) queue.push(numbered(i));
  }  // destroyed without close(): the queue stops, the writer deletes its temporary file
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace render
