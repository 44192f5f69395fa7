// The MP4 module's interface (render/modules/mp4_module.cpp, libaugscope_mp4.so): an H.264 or
// MPEG-4 encoder writing one file. VideoWriter (video_writer.h) validates its arguments, names the
// temporary file and renames it; this writes it. Errors are core::InputError naming `shown`.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

#include "render/video_writer.h"

namespace render {

class Mp4Encoder {
 public:
  virtual ~Mp4Encoder() = default;
  // 'avc1' (H.264) or 'mp4v' (MPEG-4 Part 2).
  virtual const char* codec() const = 0;
  // An 8-bit BGR or BGRA frame of the encoder's size.
  virtual void write(const cv::Mat& frame) = 0;
  // Flushes the encoder and finishes and closes the file. Throws if any of that failed.
  virtual void finish() = 0;
};

// Creates `file` (the header is written) for frames of `size` (positive, even) at `fps` (> 0).
using OpenMp4Encoder = Mp4Encoder*(const std::filesystem::path& file,
                                   const std::filesystem::path& shown, double fps, cv::Size size,
                                   const VideoEncoding& encoding);
inline constexpr const char* kMp4Module = "augscope_mp4";
inline constexpr const char* kOpenMp4Encoder = "augscope_open_mp4_encoder";

}  // namespace render
