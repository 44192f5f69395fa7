// libaugscope_mp4.so: the MP4 encoder on FFmpeg's libraries (render/mp4_encoder.h). H.264 through
// libx264 where FFmpeg has it, else MPEG-4 Part 2.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <mutex>
#include <opencv2/imgproc.hpp>
#include <string>
#include <type_traits>

#include "core/input_error.h"
#include "render/mp4_encoder.h"

namespace render {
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

// FFmpeg's objects of one file, freed together (also when the encoder's constructor throws).
struct LibavObjects {
  AVFormatContext* format = nullptr;
  AVCodecContext* encoder = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;  // YUV 4:2:0, reused
  AVPacket* packet = nullptr;
  SwsContext* convert = nullptr;

  LibavObjects() = default;
  LibavObjects(const LibavObjects&) = delete;
  LibavObjects& operator=(const LibavObjects&) = delete;
  ~LibavObjects() {
    sws_freeContext(convert);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&encoder);
    if (format && format->pb) avio_closep(&format->pb);
    avformat_free_context(format);
  }
};

class LibavEncoder final : public Mp4Encoder {
 public:
  LibavEncoder(const std::filesystem::path& file, const std::filesystem::path& shown, double fps,
               cv::Size size, const VideoEncoding& encoding)
      : shown_(shown), size_(size) {
    static std::once_flag quiet;
    std::call_once(quiet, [] { av_log_set_level(AV_LOG_ERROR); });  // x264 logs its settings
    int ret = avformat_alloc_output_context2(&av_.format, nullptr, "mp4", file.c_str());
    check(ret, "cannot make an MP4 container");

    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    codec_ = "avc1";
    if (!codec) {
      codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
      codec_ = "mp4v";
    }
    if (!codec) throw core::InputError(shown_, "FFmpeg has neither an H.264 nor an MPEG-4 encoder");
    av_.encoder = avcodec_alloc_context3(codec);
    if (!av_.encoder) throw core::InputError(shown_, "out of memory");
    const AVRational rate = av_d2q(fps, 1 << 20);
    av_.encoder->width = size.width;
    av_.encoder->height = size.height;
    av_.encoder->framerate = rate;
    av_.encoder->time_base = av_inv_q(rate);
    av_.encoder->pix_fmt = AV_PIX_FMT_YUV420P;
    av_.encoder->thread_count = kEncoderThreads;
    // Rendered figures are sRGB (BT.709 primaries). The matrix is BT.601, as OpenCV's decoder
    // assumes, and tagged so that browsers (which assume BT.709 for HD) convert back with it too.
    av_.encoder->color_primaries = AVCOL_PRI_BT709;
    av_.encoder->color_trc = AVCOL_TRC_BT709;
    av_.encoder->colorspace = AVCOL_SPC_SMPTE170M;
    av_.encoder->color_range = AVCOL_RANGE_MPEG;
    if (codec_ == std::string("avc1")) {
      av_opt_set(av_.encoder->priv_data, "preset", encoding.preset.c_str(), 0);
      av_opt_set_int(av_.encoder->priv_data, "crf", encoding.crf, 0);
    } else {
      av_.encoder->bit_rate = 4'000'000;
      av_.encoder->gop_size = 12;
    }
    if (av_.format->oformat->flags & AVFMT_GLOBALHEADER) {
      av_.encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    }
    check(avcodec_open2(av_.encoder, codec, nullptr),
          std::string("cannot open the ") + codec_ + " encoder");

    av_.stream = avformat_new_stream(av_.format, nullptr);
    if (!av_.stream) throw core::InputError(shown_, "cannot add a video stream");
    av_.stream->time_base = av_.encoder->time_base;
    avcodec_parameters_from_context(av_.stream->codecpar, av_.encoder);

    av_.frame = av_frame_alloc();
    av_.packet = av_packet_alloc();
    if (!av_.frame || !av_.packet) throw core::InputError(shown_, "out of memory");
    av_.frame->format = av_.encoder->pix_fmt;
    av_.frame->width = size.width;
    av_.frame->height = size.height;
    check(av_frame_get_buffer(av_.frame, 0), "cannot allocate a frame");

    check(avio_open(&av_.format->pb, file.c_str(), AVIO_FLAG_WRITE),
          "cannot create the video file");
    AVDictionary* options = nullptr;
    av_dict_set(&options, "movflags", "+faststart", 0);  // the index first: plays while loading
    ret = avformat_write_header(av_.format, &options);
    av_dict_free(&options);
    check(ret, "cannot write the video header");
  }

  const char* codec() const override { return codec_; }

  void write(const cv::Mat& frame) override {
    // BGR to YUV 4:2:0 has a fast path in swscale that BGRA has not: drop the alpha first.
    const cv::Mat* bgr = &frame;
    if (frame.channels() == 4) {
      cv::cvtColor(frame, bgr_, cv::COLOR_BGRA2BGR);
      bgr = &bgr_;
    }
    av_.convert = sws_getCachedContext(av_.convert, size_.width, size_.height, AV_PIX_FMT_BGR24,
                                       size_.width, size_.height, AV_PIX_FMT_YUV420P, SWS_BICUBIC,
                                       nullptr, nullptr, nullptr);
    if (!av_.convert) throw core::InputError(shown_, "cannot convert frames to YUV 4:2:0");
    check(av_frame_make_writable(av_.frame),
          "cannot reuse a video frame");  // the encoder may hold it
    const uint8_t* rows[1] = {bgr->data};
    const int strides[1] = {static_cast<int>(bgr->step[0])};
    sws_scale(av_.convert, rows, strides, 0, size_.height, av_.frame->data, av_.frame->linesize);
    av_.frame->pts = frames_++;
    check(encode(av_.frame), "cannot encode the video");
  }

  void finish() override {
    int ret = encode(nullptr);
    if (ret >= 0) ret = av_write_trailer(av_.format);
    if (ret >= 0 && av_.format->pb->error < 0) ret = av_.format->pb->error;
    const int closed = avio_closep(&av_.format->pb);
    if (ret >= 0) ret = closed;
    check(ret, "cannot finish the video");
  }

 private:
  void check(int code, const std::string& what) const {
    if (code < 0) throw core::InputError(shown_, what + ": " + avError(code));
  }

  // Sends a frame (nullptr: flush) and writes every packet the encoder has ready. Returns the
  // first error, or 0.
  int encode(const AVFrame* input) {
    int ret = avcodec_send_frame(av_.encoder, input);
    if (ret < 0) return ret;
    for (;;) {
      ret = avcodec_receive_packet(av_.encoder, av_.packet);
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return 0;
      if (ret < 0) return ret;
      av_.packet->duration = 1;  // one frame: the container's last sample needs it
      av_packet_rescale_ts(av_.packet, av_.encoder->time_base, av_.stream->time_base);
      av_.packet->stream_index = av_.stream->index;
      ret = av_interleaved_write_frame(av_.format, av_.packet);  // takes the packet's data
      if (ret < 0) return ret;
    }
  }

  std::filesystem::path shown_;
  cv::Size size_;
  const char* codec_ = "";
  LibavObjects av_;
  cv::Mat bgr_;  // a BGRA frame without its alpha, reused
  int64_t frames_ = 0;
};

}  // namespace
}  // namespace render

extern "C" render::Mp4Encoder* augscope_open_mp4_encoder(const std::filesystem::path& file,
                                                         const std::filesystem::path& shown,
                                                         double fps, cv::Size size,
                                                         const render::VideoEncoding& encoding) {
  static_assert(std::is_same_v<decltype(augscope_open_mp4_encoder), render::OpenMp4Encoder>);
  return new render::LibavEncoder(file, shown, fps, size, encoding);
}
