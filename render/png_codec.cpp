#include "render/png_codec.h"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstring>
#include <stdexcept>

namespace render {
namespace {

// libpng reports errors by calling this, which must not return: it records the message and jumps
// back to the setjmp of the function that called into libpng. Nothing between that function and
// libpng has a destructor to skip (the buffers are owned by the caller's frame).
struct PngErrors {
  std::string message;
};

[[noreturn]] void onPngError(png_structp png, png_const_charp message) {
  if (auto* errors = static_cast<PngErrors*>(png_get_error_ptr(png))) errors->message = message;
  png_longjmp(png, 1);
}

void onPngWarning(png_structp, png_const_charp) {}  // a warning leaves a readable image

void appendBytes(png_structp png, png_bytep data, png_size_t size) {
  auto* bytes = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  bytes->insert(bytes->end(), data, data + size);
}

struct ReadSource {
  const unsigned char* data;
  std::size_t size, offset;
};

void readBytes(png_structp png, png_bytep out, png_size_t size) {
  auto* source = static_cast<ReadSource*>(png_get_io_ptr(png));
  if (size > source->size - source->offset) png_error(png, "file is truncated");
  std::memcpy(out, source->data + source->offset, size);
  source->offset += size;
}

// The encoder's libpng calls, apart so that setjmp's frame holds only trivially destructible
// locals. Returns false with errors->message set when libpng failed.
bool writeRows(png_structp png, png_infop info, const cv::Mat& image, int color_type, int bit_depth,
               png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, image.cols, image.rows, bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_compression_strategy(png, Z_RLE);
  // Up, where OpenCV's writer uses Sub: figures are flat areas and lines, whose rows repeat the
  // row above, so this is both faster and smaller (docs/benchmarks.md).
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_write_info(png, info);
  if (image.channels() >= 3) png_set_bgr(png);
  if (bit_depth == 16) png_set_swap(png);  // PNG stores 16-bit samples big-endian
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

// The decoder's libpng calls (see writeRows). `out` is allocated once the header is read.
bool readRows(png_structp png, png_infop info, cv::Mat& out, std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const bool colour = (color_type & PNG_COLOR_MASK_COLOR) || color_type == PNG_COLOR_TYPE_PALETTE;
  // As OpenCV: a transparent colour makes an alpha channel for colour images only.
  const bool transparent_colour = colour && png_get_valid(png, info, PNG_INFO_tRNS) != 0;
  const bool alpha = (color_type & PNG_COLOR_MASK_ALPHA) || transparent_colour;
  const int channels = alpha ? 4 : colour ? 3 : 1;
  const int depth = bit_depth == 16 ? CV_16U : CV_8U;
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (transparent_colour) png_set_tRNS_to_alpha(png);
  if (channels >= 3 && !(color_type & PNG_COLOR_MASK_COLOR)) png_set_gray_to_rgb(png);
  if (channels >= 3) png_set_bgr(png);
  if (bit_depth == 16) png_set_swap(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_channels(png, info) != channels) png_error(png, "unexpected channel count");
  out.create(static_cast<int>(png_get_image_height(png, info)),
             static_cast<int>(png_get_image_width(png, info)), CV_MAKETYPE(depth, channels));
  rows.resize(out.rows);
  for (int r = 0; r < out.rows; ++r) rows[r] = out.ptr(r);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  return true;
}

}  // namespace

std::vector<unsigned char> encodePng(const cv::Mat& image) {
  int color_type = 0;
  switch (image.type()) {
    case CV_8UC1:
    case CV_16UC1:
      color_type = PNG_COLOR_TYPE_GRAY;
      break;
    case CV_8UC3:
      color_type = PNG_COLOR_TYPE_RGB;
      break;
    case CV_8UC4:
      color_type = PNG_COLOR_TYPE_RGB_ALPHA;
      break;
    default:
      throw std::invalid_argument("PNG holds 8-bit grey, BGR or BGRA, or 16-bit grey images");
  }
  if (image.empty()) throw std::invalid_argument("cannot write an empty image as PNG");
  const int bit_depth = image.depth() == CV_16U ? 16 : 8;
  std::vector<png_bytep> rows(image.rows);
  for (int r = 0; r < image.rows; ++r) rows[r] = const_cast<png_bytep>(image.ptr(r));
  std::vector<unsigned char> bytes;
  bytes.reserve(image.total() * image.elemSize() / 4);
  PngErrors errors;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &errors, onPngError, onPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("libpng: out of memory");
  }
  png_set_write_fn(png, &bytes, appendBytes, nullptr);
  const bool ok = writeRows(png, info, image, color_type, bit_depth, rows.data());
  png_destroy_write_struct(&png, &info);
  if (!ok) throw std::runtime_error("libpng cannot encode the image: " + errors.message);
  return bytes;
}

cv::Mat decodePng(const std::vector<unsigned char>& bytes, std::string* error) {
  cv::Mat out;
  std::vector<png_bytep> rows;
  ReadSource source{bytes.data(), bytes.size(), 0};
  PngErrors errors;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &errors, onPngError, onPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    if (error) *error = "libpng: out of memory";
    return {};
  }
  png_set_read_fn(png, &source, readBytes);
  const bool ok = readRows(png, info, out, rows);
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) {
    if (error) *error = errors.message;
    return {};
  }
  return out;
}

}  // namespace render
