// The image header reader against OpenCV's own encoders (the sizes they were given) and hand-built
// headers, and readImageForCompare's refusal of huge declared sizes before decoding.
#include "render/image_header.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "common/run_command.h"
#include "core/input_error.h"
#include "render/image_compare.h"

namespace render {
namespace {

namespace fs = std::filesystem;

struct Encoded {
  const char* extension;
  ImageFormat format;
  std::vector<int> params;
};

const std::vector<Encoded> kEncodings = {
    {".png", ImageFormat::Png, {}},
    {".jpg", ImageFormat::Jpeg, {}},
    {".jpg", ImageFormat::Jpeg, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}},
    {".tiff", ImageFormat::Tiff, {}},
    {".bmp", ImageFormat::Bmp, {}},
};

std::vector<unsigned char> encode(const Encoded& e, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(cv::imencode(e.extension, image, bytes, e.params)) << e.extension;
  return bytes;
}

TEST(ImageHeader, ReadsTheSizeEachEncoderWrote) {
  int checked = 0;
  for (const Encoded& e : kEncodings) {
    for (const cv::Size size : {cv::Size(7, 5), cv::Size(300, 2), cv::Size(1, 1025)}) {
      const auto bytes = encode(e, cv::Mat(size, CV_8UC3, cv::Scalar(10, 200, 30)));
      ASSERT_EQ(detectImageFormat(bytes), e.format) << e.extension;
      const auto declared = declaredImageSize(e.format, bytes);
      ASSERT_TRUE(declared) << e.extension;
      EXPECT_EQ(declared->width, std::uint64_t(size.width)) << e.extension;
      EXPECT_EQ(declared->height, std::uint64_t(size.height)) << e.extension;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 15);
}

// Every prefix of a file either has no size yet or already has the right one: never a size read
// past the end (ASan would tell) or from the wrong bytes.
TEST(ImageHeader, CutShortHeadersHaveNoSizeOrTheRightOne) {
  int without = 0, with = 0;
  for (const Encoded& e : kEncodings) {
    const auto bytes = encode(e, cv::Mat(9, 11, CV_8UC1, cv::Scalar(128)));
    for (size_t n = 0; n <= std::min<size_t>(bytes.size(), 1200); ++n) {
      const std::vector<unsigned char> prefix(bytes.begin(), bytes.begin() + n);
      const auto declared = declaredImageSize(e.format, prefix);
      if (!declared) {
        ++without;
        continue;
      }
      EXPECT_EQ(declared->width, 11u) << e.extension << " cut to " << n;
      EXPECT_EQ(declared->height, 9u) << e.extension << " cut to " << n;
      ++with;
    }
  }
  EXPECT_GT(without, 5 * 17);  // each format needs at least its first 18 bytes
  EXPECT_GT(with, 5);          // at least the whole file, of each
}

TEST(ImageHeader, ReadsBigEndianTiffAndTopDownBmp) {
  // "MM\0*", directory at 8: two entries, ImageWidth SHORT 300, ImageLength LONG 70000.
  const std::vector<unsigned char> tiff = {'M', 'M', 0, '*', 0, 0, 0, 8,  0,  2,  1, 0,
                                           0,   3,   0, 0,   0, 1, 1, 44, 0,  0,  1, 1,
                                           0,   4,   0, 0,   0, 1, 0, 1,  17, 112};
  ASSERT_EQ(detectImageFormat(tiff), ImageFormat::Tiff);
  const auto t = declaredImageSize(ImageFormat::Tiff, tiff);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->width, 300u);
  EXPECT_EQ(t->height, 70000u);

  auto bmp = encode(kEncodings[4], cv::Mat(6, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
  const std::int32_t top_down = -6;
  std::memcpy(&bmp[22], &top_down, 4);  // little-endian host, as the BMP field
  const auto b = declaredImageSize(ImageFormat::Bmp, bmp);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->height, 6u);
}

// Headers built to make a size check and the decoder disagree: the check must read what libtiff
// and libjpeg read, or give no size.
TEST(ImageHeader, RepeatedTiffTagsAndJpegStuffingCannotHideAHugeSize) {
  // Three entries: ImageWidth LONG 40000, ImageWidth SHORT 16 (a repeat libtiff ignores), then
  // ImageLength SHORT 40000.
  const std::vector<unsigned char> tiff = {'I', 'I', '*', 0, 8, 0, 0, 0, 3,  0,  //
                                           0,   1,   4,   0, 1, 0, 0, 0, 64, 156, 0, 0,
                                           0,   1,   3,   0, 1, 0, 0, 0, 16, 0,   0, 0,
                                           1,   1,   3,   0, 1, 0, 0, 0, 64, 156, 0, 0};
  const auto t = declaredImageSize(ImageFormat::Tiff, tiff);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->width, 40000u);
  EXPECT_EQ(t->height, 40000u);
  // A first ImageWidth of a type the check does not read (SLONG) is no size, not a skip to a
  // later entry.
  std::vector<unsigned char> slong = tiff;
  slong[12] = 9;
  EXPECT_FALSE(declaredImageSize(ImageFormat::Tiff, slong));
  // FF 00 where a marker belongs: libjpeg skips such bytes to the next marker, so the walk stops.
  const std::vector<unsigned char> jpeg = {0xFF, 0xD8, 0xFF, 0x00, 0x00, 0x0B, 0xFF, 0xC0,
                                           0x00, 0x11, 0x08, 0x80, 0x00, 0x80, 0x00, 0x03};
  EXPECT_FALSE(declaredImageSize(ImageFormat::Jpeg, jpeg));
}

TEST(ImageHeader, OtherFormatsAreNotDetected) {
  for (const std::string s : {"GIF89a....", "P6\n4 3\n255\n", "DICM", "", "B", "\x89PNG"}) {
    const std::vector<unsigned char> bytes(s.begin(), s.end());
    EXPECT_FALSE(detectImageFormat(bytes)) << s;
  }
}

void expectRefused(const fs::path& path, const std::string& part) {
  try {
    readImageForCompare(path);
    ADD_FAILURE() << path << " was read";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

// A 4x3 BMP whose header says 30000x30000: refused from the header, without the 2.7 GB a decoder
// would allocate for it.
TEST(ImageHeader, HugeDeclaredImagesAreRefusedBeforeDecoding) {
  const fs::path dir = testing_common::freshDir("image_header");
  auto bmp = encode(kEncodings[4], cv::Mat(3, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
  const std::int32_t side = 30000;
  std::memcpy(&bmp[18], &side, 4);
  std::memcpy(&bmp[22], &side, 4);
  std::ofstream(dir / "huge.bmp", std::ios::binary)
      .write(reinterpret_cast<const char*>(bmp.data()), std::streamsize(bmp.size()));
  expectRefused(dir / "huge.bmp", "huge.bmp: BMP declares 30000x30000 pixels, more than the");
  std::ofstream(dir / "anim.gif") << "GIF89a\x04\x00\x03\x00";
  expectRefused(dir / "anim.gif",
                "anim.gif: not a readable image (expected PNG, JPEG, TIFF or BMP)");
  std::ofstream(dir / "cut.jpg", std::ios::binary).write("\xFF\xD8\xFF\xE0\x00\x10JFIF", 10);
  expectRefused(dir / "cut.jpg", "cut.jpg: corrupt JPEG (no image size in its header)");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace render
