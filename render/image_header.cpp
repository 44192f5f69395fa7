#include "render/image_header.h"

#include <algorithm>
#include <cstdlib>

namespace render {
namespace {

using Bytes = std::span<const unsigned char>;

std::uint32_t littleEndian(Bytes b, size_t at, int n) {
  std::uint32_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | b[at + i];
  return v;
}

bool startsWith(Bytes b, std::initializer_list<unsigned char> magic) {
  return b.size() >= magic.size() && std::equal(magic.begin(), magic.end(), b.begin());
}

// IHDR is the first chunk: length (4), "IHDR", width and height (4 each, big-endian).
std::optional<DeclaredSize> pngSize(Bytes b) {
  if (b.size() < 24 || !std::equal(b.begin() + 12, b.begin() + 16, "IHDR")) return std::nullopt;
  return DeclaredSize{readBigEndian(b, 16, 4), readBigEndian(b, 20, 4)};
}

// Walks the marker segments to the first frame header SOFn (C0..CF but C4 DHT, C8 JPG, CC DAC):
// length (2), precision (1), height (2), width (2). A scan before any frame means no size.
std::optional<DeclaredSize> jpegSize(Bytes b) {
  size_t pos = 2;
  while (pos + 4 <= b.size()) {
    if (b[pos] != 0xFF) return std::nullopt;
    const unsigned char marker = b[pos + 1];
    if (marker == 0xFF) {  // fill byte
      ++pos;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length field
      pos += 2;
      continue;
    }
    // A scan or the end before any frame; FF 00 is stuffing, not a marker, where libjpeg would
    // resynchronize on a later marker than this walk reads.
    if (marker == 0xDA || marker == 0xD9 || marker == 0x00) return std::nullopt;
    const size_t length = readBigEndian(b, pos + 2, 2);
    const bool frame =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (length < 7 || pos + 9 > b.size()) return std::nullopt;
      return DeclaredSize{readBigEndian(b, pos + 7, 2), readBigEndian(b, pos + 5, 2)};
    }
    if (length < 2) return std::nullopt;
    pos += 2 + length;
  }
  return std::nullopt;
}

// The first image file directory: entry count (2), then 12-byte entries of tag (2), type (2),
// count (4) and a value that fits in 4 bytes: SHORT (type 3) or LONG (type 4) for the sizes. The
// first ImageWidth and ImageLength count, as in libtiff; another type for them is no size.
std::optional<DeclaredSize> tiffSize(Bytes b) {
  if (b.size() < 8) return std::nullopt;
  const bool little = b[0] == 'I';
  auto read = [&](size_t at, int n) {
    return little ? littleEndian(b, at, n) : readBigEndian(b, at, n);
  };
  const size_t ifd = read(4, 4);
  if (ifd + 2 > b.size()) return std::nullopt;
  const size_t entries = read(ifd, 2);
  std::optional<std::uint64_t> width, height;
  for (size_t i = 0; i < entries; ++i) {
    const size_t e = ifd + 2 + 12 * i;
    if (e + 12 > b.size()) return std::nullopt;
    const std::uint32_t tag = read(e, 2), type = read(e + 2, 2);
    if (tag != 256 && tag != 257) continue;
    std::optional<std::uint64_t>& size = tag == 256 ? width : height;
    if (size) continue;                               // libtiff keeps the first of repeated tags
    if (type != 3 && type != 4) return std::nullopt;  // a size type this check does not read
    size = read(e + 8, type == 3 ? 2 : 4);
  }
  if (!width || !height) return std::nullopt;
  return DeclaredSize{*width, *height};
}

// After the 14-byte file header, the info header's size (4) tells the old OS/2 core header (16-bit
// sizes) from the Windows ones (signed 32-bit width and height; a negative height runs top-down).
std::optional<DeclaredSize> bmpSize(Bytes b) {
  if (b.size() < 18) return std::nullopt;
  const std::uint32_t header = littleEndian(b, 14, 4);
  if (header == 12) {
    if (b.size() < 22) return std::nullopt;
    return DeclaredSize{littleEndian(b, 18, 2), littleEndian(b, 20, 2)};
  }
  if (b.size() < 26) return std::nullopt;
  const auto width = static_cast<std::int32_t>(littleEndian(b, 18, 4));
  const auto height = static_cast<std::int32_t>(littleEndian(b, 22, 4));
  if (width < 0) return std::nullopt;
  return DeclaredSize{std::uint64_t(width), std::uint64_t(std::llabs(height))};
}

}  // namespace

std::uint32_t readBigEndian(Bytes b, size_t at, int n) {
  std::uint32_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | b[at + i];
  return v;
}

std::string imageFormatName(ImageFormat format) {
  switch (format) {
    case ImageFormat::Png:
      return "PNG";
    case ImageFormat::Jpeg:
      return "JPEG";
    case ImageFormat::Tiff:
      return "TIFF";
    case ImageFormat::Bmp:
      return "BMP";
  }
  return "image";
}

std::optional<ImageFormat> detectImageFormat(Bytes bytes) {
  if (startsWith(bytes, {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'})) return ImageFormat::Png;
  if (startsWith(bytes, {0xFF, 0xD8, 0xFF})) return ImageFormat::Jpeg;
  if (startsWith(bytes, {'I', 'I', '*', 0}) || startsWith(bytes, {'M', 'M', 0, '*'}))
    return ImageFormat::Tiff;
  if (startsWith(bytes, {'B', 'M'})) return ImageFormat::Bmp;
  return std::nullopt;
}

std::optional<DeclaredSize> declaredImageSize(ImageFormat format, Bytes bytes) {
  switch (format) {
    case ImageFormat::Png:
      return pngSize(bytes);
    case ImageFormat::Jpeg:
      return jpegSize(bytes);
    case ImageFormat::Tiff:
      return tiffSize(bytes);
    case ImageFormat::Bmp:
      return bmpSize(bytes);
  }
  return std::nullopt;
}

}  // namespace render
