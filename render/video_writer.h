// An MP4 writer on FFmpeg's libraries: H.264 (libx264, 'avc1') where FFmpeg has it, else MPEG-4
// Part 2 ('mp4v'). Frames go to a temporary file that close() renames into place; destroying a
// writer that was not closed deletes the temporary file (no partial videos). Frame sizes must be
// even (4:2:0 chroma). The same frames give the same bytes on any machine (a fixed encoder thread
// count: x264 is deterministic for a given one). The encoder is in the MP4 module
// (render/mp4_encoder.h), which a process loads on its first video.
#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace render {

// x264's speed/size trade-off and constant-rate factor (lower: larger, closer to the frames).
// "veryfast" keeps a figure video's size of "medium" at half its CPU (docs/benchmarks.md).
struct VideoEncoding {
  std::string preset = "veryfast";
  int crf = 23;
};

class Mp4Encoder;  // mp4_encoder.h, in the MP4 module

class VideoWriter {
 public:
  VideoWriter(std::filesystem::path path, double fps, cv::Size size, VideoEncoding encoding = {});
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // BGR or BGRA (alpha dropped) 8-bit frame of exactly the writer's size.
  void write(const cv::Mat& frame);
  // Flushes the encoder, finishes the file (index at the front, for streaming) and renames it.
  void close();
  const std::string& codec() const { return codec_; }
  int frames() const { return frames_; }

 private:
  std::filesystem::path path_, temp_;
  cv::Size size_;
  std::string codec_;
  int frames_ = 0;
  std::unique_ptr<Mp4Encoder> encoder_;  // null once closed
};

}  // namespace render
