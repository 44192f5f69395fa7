// The libpng codec against OpenCV's own PNG codec (the oracle; the tests link imgcodecs): files of
// every PNG colour type and bit depth, written here byte by byte with zlib, decode to the same
// Mat, and what encodePng writes OpenCV reads back exactly.
#include "render/png_codec.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

namespace {

void appendBe32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<unsigned char>(v >> shift));
}

void appendChunk(std::vector<unsigned char>& png, const char* type,
                 const std::vector<unsigned char>& data) {
  appendBe32(png, static_cast<std::uint32_t>(data.size()));
  std::vector<unsigned char> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  png.insert(png.end(), body.begin(), body.end());
  appendBe32(png, static_cast<std::uint32_t>(::crc32(0, body.data(), body.size())));
}

struct PngCase {
  std::string name;
  int color_type;  // 0 grey, 2 RGB, 3 palette, 4 grey + alpha, 6 RGBA
  int bit_depth;
  bool transparent_colour;  // a tRNS chunk
};

int samplesPerPixel(int color_type) {
  switch (color_type) {
    case 2:
      return 3;
    case 4:
      return 2;
    case 6:
      return 4;
    default:
      return 1;
  }
}

// A 13x7 PNG of random samples (palette indices within a 5-entry palette), rows unfiltered.
std::vector<unsigned char> syntheticPng(const PngCase& c, std::mt19937& rng) {
  constexpr int kWidth = 13, kHeight = 7, kPaletteSize = 5;
  const int bits_per_pixel = samplesPerPixel(c.color_type) * c.bit_depth;
  const int row_bytes = (kWidth * bits_per_pixel + 7) / 8;
  std::vector<unsigned char> raw;
  for (int y = 0; y < kHeight; ++y) {
    raw.push_back(0);  // filter type None
    std::vector<unsigned char> row(row_bytes, 0);
    for (int x = 0; x < kWidth * samplesPerPixel(c.color_type); ++x) {
      const int max = c.color_type == 3 ? kPaletteSize - 1 : (1 << std::min(c.bit_depth, 16)) - 1;
      const unsigned value = std::uniform_int_distribution<unsigned>(0, max)(rng);
      if (c.bit_depth == 16) {
        row[2 * x] = static_cast<unsigned char>(value >> 8);
        row[2 * x + 1] = static_cast<unsigned char>(value);
      } else if (c.bit_depth == 8) {
        row[x] = static_cast<unsigned char>(value);
      } else {
        const int bit = x * c.bit_depth;
        row[bit / 8] |= static_cast<unsigned char>(value << (8 - c.bit_depth - bit % 8));
      }
    }
    raw.insert(raw.end(), row.begin(), row.end());
  }
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<unsigned char> header;
  appendBe32(header, kWidth);
  appendBe32(header, kHeight);
  header.insert(header.end(), {static_cast<unsigned char>(c.bit_depth),
                               static_cast<unsigned char>(c.color_type), 0, 0, 0});
  appendChunk(png, "IHDR", header);
  if (c.color_type == 3) {
    std::vector<unsigned char> palette;
    for (int i = 0; i < 3 * kPaletteSize; ++i) palette.push_back(static_cast<unsigned char>(rng()));
    appendChunk(png, "PLTE", palette);
  }
  if (c.transparent_colour) {
    std::vector<unsigned char> trns;
    if (c.color_type == 3) {
      trns = {0, 128, 255};  // the first three entries' alphas
    } else {
      // The transparent colour: one 16-bit sample per channel.
      for (int s = 0; s < samplesPerPixel(c.color_type); ++s) trns.insert(trns.end(), {0, 1});
    }
    appendChunk(png, "tRNS", trns);
  }
  uLongf size = compressBound(raw.size());
  std::vector<unsigned char> compressed(size);
  EXPECT_EQ(compress(compressed.data(), &size, raw.data(), raw.size()), Z_OK);
  compressed.resize(size);
  appendChunk(png, "IDAT", compressed);
  appendChunk(png, "IEND", {});
  return png;
}

bool sameMat(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(PngCodec, DecodesEveryColourTypeAndDepthAsOpenCvDoes) {
  const std::vector<PngCase> cases = {
      {"grey 1", 0, 1, false},         {"grey 2", 0, 2, false},
      {"grey 4", 0, 4, false},         {"grey 8", 0, 8, false},
      {"grey 16", 0, 16, false},       {"grey 8 tRNS", 0, 8, true},
      {"rgb 8", 2, 8, false},          {"rgb 16", 2, 16, false},
      {"rgb 8 tRNS", 2, 8, true},      {"rgb 16 tRNS", 2, 16, true},
      {"palette 1", 3, 1, false},      {"palette 2", 3, 2, false},
      {"palette 4", 3, 4, false},      {"palette 8", 3, 8, false},
      {"palette 8 tRNS", 3, 8, true},  {"grey+alpha 8", 4, 8, false},
      {"grey+alpha 16", 4, 16, false}, {"rgba 8", 6, 8, false},
      {"rgba 16", 6, 16, false}};
  std::mt19937 rng(7);
  int compared = 0;
  for (const PngCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::vector<unsigned char> png = syntheticPng(c, rng);
    const cv::Mat expected = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(expected.empty());
    std::string error;
    const cv::Mat actual = render::decodePng(png, &error);
    ASSERT_FALSE(actual.empty()) << error;
    EXPECT_EQ(actual.type(), expected.type());
    EXPECT_TRUE(sameMat(actual, expected));
    ++compared;
  }
  EXPECT_EQ(compared, 19);
}

TEST(PngCodec, DecodesAnInterlacedFileAsOpenCvDoes) {
  // Adam7 interlacing: OpenCV cannot write it, so the file is ImageMagick's (tests/data/png/).
  const std::filesystem::path path =
      std::filesystem::path(AUGSCOPE_SOURCE_DIR_PATH) / "tests/data/png/interlaced.png";
  const cv::Mat expected = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(expected.empty()) << path;
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  const cv::Mat actual = render::decodePng(bytes);
  EXPECT_TRUE(sameMat(actual, expected));
  EXPECT_GT(cv::countNonZero(expected.reshape(1) != expected.reshape(1).at<unsigned char>(0)), 0)
      << "the fixture must not be one colour";
}

TEST(PngCodec, EncodesWhatOpenCvReadsBackExactly) {
  std::mt19937 rng(3);
  int compared = 0;
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1}) {
    cv::Mat image(37, 53, type);
    cv::randu(image, 0, type == CV_16UC1 ? 65536 : 256);
    image(cv::Rect(0, 0, 20, 10)).setTo(cv::Scalar::all(7));  // a flat area, as figures have
    const std::vector<unsigned char> png = render::encodePng(image);
    const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    EXPECT_TRUE(sameMat(back, image)) << "type " << type;
    EXPECT_TRUE(sameMat(render::decodePng(png), image)) << "type " << type;
    ++compared;
  }
  EXPECT_EQ(compared, 4);
  EXPECT_THROW(render::encodePng(cv::Mat(4, 4, CV_32FC1, 0.f)), std::invalid_argument);
}

TEST(PngCodec, RefusesTruncatedAndCorruptFilesWithLibpngsReason) {
  std::mt19937 rng(1);
  const std::vector<unsigned char> png = syntheticPng({"rgb 8", 2, 8, false}, rng);
  std::string error;
  const std::vector<unsigned char> truncated(png.begin(), png.begin() + png.size() / 2);
  EXPECT_TRUE(render::decodePng(truncated, &error).empty());
  EXPECT_FALSE(error.empty());
  std::vector<unsigned char> corrupt = png;
  const auto idat =
      std::search(corrupt.begin(), corrupt.end(), std::begin("IDAT"), std::begin("IDAT") + 4);
  ASSERT_NE(idat, corrupt.end());
  idat[6] ^= 0xff;  // inside the compressed data, which libpng inflates before the CRC
  error.clear();
  EXPECT_TRUE(render::decodePng(corrupt, &error).empty());
  EXPECT_NE(error.find("IDAT"), std::string::npos) << error;
}

}  // namespace
