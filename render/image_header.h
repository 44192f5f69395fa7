// The format and declared size of an encoded image, read from its header alone: a file that
// declares a huge image is refused before a decoder allocates for it (OpenCV's own limit is 2^30
// pixels, gigabytes per image).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace render {

// The formats augscope reads images in (compare's goldens, Python's read_image).
enum class ImageFormat { Png, Jpeg, Tiff, Bmp };

std::string imageFormatName(ImageFormat format);

// The n-byte (n ≤ 4) unsigned big-endian number at bytes[at] (the caller checks the bounds).
std::uint32_t readBigEndian(std::span<const unsigned char> bytes, size_t at, int n);

// By magic bytes: PNG signature, JPEG SOI (FF D8 FF), classic TIFF ("II*\0" or "MM\0*"), BMP "BM".
std::optional<ImageFormat> detectImageFormat(std::span<const unsigned char> bytes);

struct DeclaredSize {
  std::uint64_t width = 0, height = 0;
};

// The width and height the header declares: PNG's IHDR, JPEG's first SOFn frame header, the first
// TIFF directory's ImageWidth and ImageLength, BMP's info header (|height|, as rows may run down or
// up). nullopt when the header is cut short or has no size.
std::optional<DeclaredSize> declaredImageSize(ImageFormat format,
                                              std::span<const unsigned char> bytes);

}  // namespace render
