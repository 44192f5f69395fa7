// The MP4 writer, decoded by OpenCV's reader (another path through FFmpeg than the writer's): frame
// count, size and colour, the codec, the stream's tags and index position, bytes that depend only
// on the frames, and no file left by an abandoned or failed writer.
#include "render/video_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/videoio.hpp>
#include <string>

#include "common/run_command.h"
#include "core/input_error.h"

namespace render {
namespace {
namespace fs = std::filesystem;

int filesIn(const fs::path& dir) {
  return static_cast<int>(testing_common::filesIn(dir).size());
}

// Twelve frames of one colour each, from (B, G, R) = (0, 100, 255) to (220, 100, 35), with a
// moving white square so that the encoder has motion to code.
void writeClip(const fs::path& path) {
  VideoWriter video(path, 25.0, cv::Size(160, 96));
  EXPECT_EQ(video.codec(), "avc1");  // Debian's FFmpeg has libx264 (scripts/install_deps.sh)
  for (int i = 0; i < 12; ++i) {
    cv::Mat frame(96, 160, CV_8UC4, cv::Scalar(20 * i, 100, 255 - 20 * i, 255));
    frame(cv::Rect(8 * i, 30, 16, 16)).setTo(cv::Scalar(255, 255, 255, 255));
    video.write(frame);
  }
  EXPECT_THROW(video.write(cv::Mat(96, 162, CV_8UC3)), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));  // only the temporary exists until close()
  video.close();
  EXPECT_EQ(video.frames(), 12);
}

TEST(VideoWriter, DecodesWithExpectedFramesSizeAndColour) {
  const fs::path dir = testing_common::freshDir("video_writer_decode");
  const fs::path path = dir / "clip.mp4";
  writeClip(path);
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(filesIn(dir), 1);
  cv::VideoCapture cap(path.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_COUNT), 12);
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 25.0, 1e-6);
  int frames = 0;
  cv::Mat frame, last;
  while (cap.read(frame)) {
    EXPECT_EQ(frame.size(), cv::Size(160, 96));
    last = frame.clone();
    ++frames;
  }
  EXPECT_EQ(frames, 12);
  ASSERT_FALSE(last.empty());
  // The last frame away from its square is (B, G, R) = (220, 100, 35): lossy, so within a few
  // levels (a wrong colour matrix moves this saturated colour by more).
  const cv::Scalar mean = cv::mean(last(cv::Rect(0, 60, 160, 36)));
  EXPECT_NEAR(mean[0], 220, 4);
  EXPECT_NEAR(mean[1], 100, 4);
  EXPECT_NEAR(mean[2], 35, 4);
  // The square moved with the frames: white where the last frame drew it.
  const cv::Scalar square = cv::mean(last(cv::Rect(8 * 11 + 4, 34, 8, 8)));
  EXPECT_GT(square[1], 230);
  fs::remove_all(dir);
}

TEST(VideoWriter, StreamIsTaggedAndIndexedFirst) {
  const fs::path dir = testing_common::freshDir("video_writer_tags");
  writeClip(dir / "clip.mp4");
  const std::string bytes = testing_common::slurp(dir / "clip.mp4");
  const std::size_t moov = bytes.find("moov"), mdat = bytes.find("mdat");
  ASSERT_NE(moov, std::string::npos);
  ASSERT_NE(mdat, std::string::npos);
  EXPECT_LT(moov, mdat);  // faststart: a browser plays it before the whole file has arrived
  EXPECT_NE(bytes.find("avc1"), std::string::npos);
  // x264 records its options in the stream: "veryfast" has no trellis quantization ("medium",
  // FFmpeg's default, has trellis=1).
  EXPECT_NE(bytes.find("trellis=0"), std::string::npos);
  const testing_common::CommandResult probe = testing_common::runProgram(
      "/usr/bin/ffprobe", {"-v", "error", "-show_entries", "stream=color_space,color_primaries",
                           "-of", "csv=p=0", (dir / "clip.mp4").string()});
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  EXPECT_EQ(probe.out, "smpte170m,bt709\n");
  fs::remove_all(dir);
}

TEST(VideoWriter, SameFramesGiveSameBytes) {
  const fs::path dir = testing_common::freshDir("video_writer_same");
  writeClip(dir / "a.mp4");
  writeClip(dir / "b.mp4");
  const std::string a = testing_common::slurp(dir / "a.mp4");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, testing_common::slurp(dir / "b.mp4"));
  fs::remove_all(dir);
}

TEST(VideoWriter, AbandonedVideoLeavesNothing) {
  const fs::path dir = testing_common::freshDir("video_writer_abandoned");
  {
    VideoWriter video(dir / "clip.mp4", 10.0, cv::Size(64, 64));
    video.write(cv::Mat(64, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
  }
  EXPECT_EQ(filesIn(dir), 0);
  EXPECT_THROW(VideoWriter(dir / "odd.mp4", 10.0, cv::Size(63, 64)), std::invalid_argument);
  EXPECT_THROW(VideoWriter(dir / "slow.mp4", 0.0, cv::Size(64, 64)), std::invalid_argument);
  EXPECT_EQ(filesIn(dir), 0);
  fs::remove_all(dir);
}

TEST(VideoWriter, MissingFolderIsAnInputError) {
  const fs::path dir = testing_common::freshDir("video_writer_missing");
  EXPECT_THROW(VideoWriter(dir / "no" / "clip.mp4", 10.0, cv::Size(64, 64)), core::InputError);
  EXPECT_EQ(filesIn(dir), 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace render
