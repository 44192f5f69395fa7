#include "render/video_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <mutex>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <system_error>

#include "core/input_error.h"
#include "render/image_io.h"

namespace render {
namespace fs = std::filesystem;

namespace {

std::string avError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// The encoder's thread count: fixed, so that the bytes do not depend on the machine; one, because
// the encoder runs beside the renderer, which keeps the cores busy (more threads only compete:
// docs/benchmarks.md).
constexpr int kEncoderThreads = 1;

}  // namespace

struct VideoWriter::Impl {
  AVFormatContext* format = nullptr;
  AVCodecContext* encoder = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;  // YUV 4:2:0, reused
  AVPacket* packet = nullptr;
  SwsContext* convert = nullptr;
  cv::Mat bgr;        // a BGRA frame without its alpha, reused
  bool open = false;  // the file is created and its header written

  ~Impl() {
    sws_freeContext(convert);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&encoder);
    if (format && format->pb) avio_closep(&format->pb);
    avformat_free_context(format);
  }

  // Sends a frame (nullptr: flush) and writes every packet the encoder has ready. Returns the
  // first error, or 0.
  int encode(const AVFrame* input) {
    int ret = avcodec_send_frame(encoder, input);
    if (ret < 0) return ret;
    for (;;) {
      ret = avcodec_receive_packet(encoder, packet);
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return 0;
      if (ret < 0) return ret;
      packet->duration = 1;  // one frame: the container's last sample needs it
      av_packet_rescale_ts(packet, encoder->time_base, stream->time_base);
      packet->stream_index = stream->index;
      ret = av_interleaved_write_frame(format, packet);  // takes the packet's data
      if (ret < 0) return ret;
    }
  }
};

VideoWriter::VideoWriter(fs::path path, double fps, cv::Size size, VideoEncoding encoding)
    : path_(std::move(path)), size_(size), impl_(std::make_unique<Impl>()) {
  if (size.width <= 0 || size.height <= 0 || size.width % 2 || size.height % 2) {
    throw std::invalid_argument(path_.filename().string() + ": video frame size " +
                                std::to_string(size.width) + "x" + std::to_string(size.height) +
                                " must be positive and even");
  }
  if (!(fps > 0)) throw std::invalid_argument(path_.filename().string() + ": fps must be positive");
  static std::once_flag quiet;
  std::call_once(quiet, [] { av_log_set_level(AV_LOG_ERROR); });  // x264 logs its settings
  temp_ = temporaryPathFor(path_);
  Impl& m = *impl_;
  const auto fail = [&](const std::string& what, int code) {
    impl_.reset();
    std::error_code ec;
    fs::remove(temp_, ec);
    throw core::InputError(path_, what + (code ? ": " + avError(code) : std::string()));
  };
  int ret = avformat_alloc_output_context2(&m.format, nullptr, "mp4", temp_.c_str());
  if (ret < 0) fail("cannot make an MP4 container", ret);

  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  codec_ = "avc1";
  if (!codec) {
    codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
    codec_ = "mp4v";
  }
  if (!codec) fail("FFmpeg has neither an H.264 nor an MPEG-4 encoder", 0);
  m.encoder = avcodec_alloc_context3(codec);
  const AVRational rate = av_d2q(fps, 1 << 20);
  m.encoder->width = size.width;
  m.encoder->height = size.height;
  m.encoder->framerate = rate;
  m.encoder->time_base = av_inv_q(rate);
  m.encoder->pix_fmt = AV_PIX_FMT_YUV420P;
  m.encoder->thread_count = kEncoderThreads;
  // Rendered figures are sRGB (BT.709 primaries). The matrix is BT.601, as OpenCV's decoder
  // assumes, and tagged so that browsers (which assume BT.709 for HD) convert back with it too.
  m.encoder->color_primaries = AVCOL_PRI_BT709;
  m.encoder->color_trc = AVCOL_TRC_BT709;
  m.encoder->colorspace = AVCOL_SPC_SMPTE170M;
  m.encoder->color_range = AVCOL_RANGE_MPEG;
  if (codec_ == "avc1") {
    av_opt_set(m.encoder->priv_data, "preset", encoding.preset.c_str(), 0);
    av_opt_set_int(m.encoder->priv_data, "crf", encoding.crf, 0);
  } else {
    m.encoder->bit_rate = 4'000'000;
    m.encoder->gop_size = 12;
  }
  if (m.format->oformat->flags & AVFMT_GLOBALHEADER) {
    m.encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  }
  ret = avcodec_open2(m.encoder, codec, nullptr);
  if (ret < 0) fail("cannot open the " + codec_ + " encoder", ret);

  m.stream = avformat_new_stream(m.format, nullptr);
  if (!m.stream) fail("cannot add a video stream", 0);
  m.stream->time_base = m.encoder->time_base;
  avcodec_parameters_from_context(m.stream->codecpar, m.encoder);

  m.frame = av_frame_alloc();
  m.packet = av_packet_alloc();
  if (!m.frame || !m.packet) fail("out of memory", 0);
  m.frame->format = m.encoder->pix_fmt;
  m.frame->width = size.width;
  m.frame->height = size.height;
  ret = av_frame_get_buffer(m.frame, 0);
  if (ret < 0) fail("cannot allocate a frame", ret);

  ret = avio_open(&m.format->pb, temp_.c_str(), AVIO_FLAG_WRITE);
  if (ret < 0) fail("cannot create the video file", ret);
  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "+faststart", 0);  // the index first: plays while loading
  ret = avformat_write_header(m.format, &options);
  av_dict_free(&options);
  if (ret < 0) fail("cannot write the video header", ret);
  m.open = true;
}

VideoWriter::~VideoWriter() {
  if (impl_ && impl_->open) {
    impl_.reset();
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void VideoWriter::write(const cv::Mat& frame) {
  if (!impl_ || !impl_->open) {
    throw std::logic_error(path_.filename().string() + ": write after close");
  }
  if (frame.size() != size_ || frame.depth() != CV_8U ||
      (frame.channels() != 3 && frame.channels() != 4)) {
    throw std::invalid_argument(path_.filename().string() + ": frame " +
                                std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                                " with " + std::to_string(frame.channels()) +
                                " channels, expected 8-bit BGR(A) " + std::to_string(size_.width) +
                                "x" + std::to_string(size_.height));
  }
  Impl& m = *impl_;
  // BGR to YUV 4:2:0 has a fast path in swscale that BGRA has not: drop the alpha first.
  const cv::Mat* bgr = &frame;
  if (frame.channels() == 4) {
    cv::cvtColor(frame, m.bgr, cv::COLOR_BGRA2BGR);
    bgr = &m.bgr;
  }
  m.convert = sws_getCachedContext(m.convert, size_.width, size_.height, AV_PIX_FMT_BGR24,
                                   size_.width, size_.height, AV_PIX_FMT_YUV420P, SWS_BICUBIC,
                                   nullptr, nullptr, nullptr);
  if (!m.convert) throw core::InputError(path_, "cannot convert frames to YUV 4:2:0");
  int ret = av_frame_make_writable(m.frame);  // the encoder may still hold the last one
  if (ret < 0) throw core::InputError(path_, "cannot reuse a video frame: " + avError(ret));
  const uint8_t* rows[1] = {bgr->data};
  const int strides[1] = {static_cast<int>(bgr->step[0])};
  sws_scale(m.convert, rows, strides, 0, size_.height, m.frame->data, m.frame->linesize);
  m.frame->pts = frames_;
  ret = m.encode(m.frame);
  if (ret < 0) throw core::InputError(path_, "cannot encode the video: " + avError(ret));
  ++frames_;
}

void VideoWriter::close() {
  if (!impl_ || !impl_->open) return;
  Impl& m = *impl_;
  m.open = false;
  int ret = m.encode(nullptr);
  if (ret >= 0) ret = av_write_trailer(m.format);
  if (ret >= 0 && m.format->pb->error < 0) ret = m.format->pb->error;
  const int closed = avio_closep(&m.format->pb);
  if (ret >= 0) ret = closed;
  impl_.reset();
  std::error_code ec;
  if (ret < 0) {
    fs::remove(temp_, ec);
    throw core::InputError(path_, "cannot finish the video: " + avError(ret));
  }
  fs::rename(temp_, path_, ec);
  if (ec) {
    fs::remove(temp_, ec);
    throw core::InputError(path_, "cannot rename the finished video into place: " + ec.message());
  }
}

}  // namespace render
