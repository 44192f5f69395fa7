#include "render/video_writer.h"

#include <stdexcept>
#include <system_error>

#include "core/input_error.h"
#include "core/module_loader.h"
#include "render/image_io.h"
#include "render/mp4_encoder.h"

namespace render {
namespace fs = std::filesystem;

VideoWriter::VideoWriter(fs::path path, double fps, cv::Size size, VideoEncoding encoding)
    : path_(std::move(path)), size_(size) {
  if (size.width <= 0 || size.height <= 0 || size.width % 2 || size.height % 2) {
    throw std::invalid_argument(path_.filename().string() + ": video frame size " +
                                std::to_string(size.width) + "x" + std::to_string(size.height) +
                                " must be positive and even");
  }
  if (!(fps > 0)) throw std::invalid_argument(path_.filename().string() + ": fps must be positive");
  temp_ = temporaryPathFor(path_);
  // The encoder lives in the MP4 module, which loads FFmpeg's libraries (core/module_loader.h).
  auto* open = core::moduleFunction<OpenMp4Encoder>(kMp4Module, kOpenMp4Encoder);
  try {
    encoder_.reset(open(temp_, path_, fps, size, encoding));
  } catch (...) {
    std::error_code ec;
    fs::remove(temp_, ec);
    throw;
  }
  codec_ = encoder_->codec();
}

VideoWriter::~VideoWriter() {
  if (encoder_) {
    encoder_.reset();
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void VideoWriter::write(const cv::Mat& frame) {
  if (!encoder_) throw std::logic_error(path_.filename().string() + ": write after close");
  if (frame.size() != size_ || frame.depth() != CV_8U ||
      (frame.channels() != 3 && frame.channels() != 4)) {
    throw std::invalid_argument(path_.filename().string() + ": frame " +
                                std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                                " with " + std::to_string(frame.channels()) +
                                " channels, expected 8-bit BGR(A) " + std::to_string(size_.width) +
                                "x" + std::to_string(size_.height));
  }
  encoder_->write(frame);
  ++frames_;
}

void VideoWriter::close() {
  if (!encoder_) return;
  std::unique_ptr<Mp4Encoder> encoder = std::move(encoder_);
  std::error_code ec;
  try {
    encoder->finish();
  } catch (...) {
    encoder.reset();
    fs::remove(temp_, ec);
    throw;
  }
  encoder.reset();
  fs::rename(temp_, path_, ec);
  if (ec) {
    fs::remove(temp_, ec);
    throw core::InputError(path_, "cannot rename the finished video into place: " + ec.message());
  }
}

}  // namespace render
