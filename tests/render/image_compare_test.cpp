// The image comparison engine on synthetic images with known differences: identical images,
// one-pixel shifts, a recoloured region (and where the diff image marks it), small noise, SSIM
// against an analytic value and a direct implementation, alpha handling, errors and speed.
#include "render/image_compare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/run_command.h"
#include "core/input_error.h"

namespace render {
namespace {

namespace fs = std::filesystem;

// A render-like BGR image: a smooth background gradient, an anti-aliased disc, a line and a box.
cv::Mat sceneImage(int width = 320, int height = 240) {
  cv::Mat m(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(40 + 150 * x / width),
                                        static_cast<uchar>(60 + 120 * y / height), 90);
  const double s = width / 320.0;
  cv::circle(m, cv::Point(int(110 * s), int(120 * s)), int(60 * s), cv::Scalar(30, 200, 230),
             cv::FILLED, cv::LINE_AA);
  cv::line(m, cv::Point(int(20 * s), int(220 * s)), cv::Point(int(300 * s), int(30 * s)),
           cv::Scalar(220, 220, 220), std::max(1, int(3 * s)), cv::LINE_AA);
  cv::rectangle(m, cv::Rect(int(200 * s), int(140 * s), int(80 * s), int(60 * s)),
                cv::Scalar(200, 60, 40), cv::FILLED);
  return m;
}

// The image moved by (dx, dy) pixels; uncovered pixels repeat the border.
cv::Mat shifted(const cv::Mat& m, int dx, int dy) {
  cv::Mat out;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::warpAffine(m, out, M, m.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  return out;
}

bool isMagenta(const cv::Vec3b& p) {
  return p == cv::Vec3b(255, 0, 255);
}

TEST(ImageCompare, DefaultResultSaysNotRun) {
  const CompareResult r;
  EXPECT_FALSE(r.compared);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.explanation(), "comparison not run");
}

TEST(ImageCompare, IdenticalImagesPassWithZeroMetrics) {
  const cv::Mat a = sceneImage();
  CompareOptions o;
  o.diff_when_passed = true;
  const CompareResult r = compareImages(a, a.clone(), o);
  EXPECT_TRUE(r.compared);
  EXPECT_TRUE(r.passed) << r.explanation();
  EXPECT_EQ(r.pixels_over, 0);
  EXPECT_EQ(r.pixels_total, 320 * 240);
  EXPECT_EQ(r.fraction_over, 0.0);
  EXPECT_EQ(r.max_abs_diff, 0);
  EXPECT_EQ(r.rms, 0.0);
  EXPECT_DOUBLE_EQ(r.ssim, 1.0);
  EXPECT_TRUE(r.failed.empty());
  EXPECT_TRUE(r.over_bounds.empty());
  ASSERT_EQ(r.diff.type(), CV_8UC3);
  ASSERT_EQ(r.diff.size(), a.size());
  // No differences: the diff image is the expected image's grey at 30%.
  cv::Mat grey;
  cv::cvtColor(a, grey, cv::COLOR_BGR2GRAY);
  const cv::Vec3b p = r.diff.at<cv::Vec3b>(10, 10);
  EXPECT_EQ(p[0], p[1]);
  EXPECT_EQ(p[1], p[2]);
  EXPECT_NEAR(p[0], 0.3 * grey.at<uchar>(10, 10), 1.0);
  EXPECT_EQ(r.explanation().rfind("match: 0 of 76800 pixels", 0), 0u) << r.explanation();
  // By default a match draws no diff image.
  EXPECT_TRUE(compareImages(a, a).diff.empty());
}

TEST(ImageCompare, OnePixelShiftFailsWithoutShiftAndPassesWithShift1) {
  const cv::Mat a = sceneImage();
  for (const cv::Point d : {cv::Point(1, 0), cv::Point(0, -1), cv::Point(1, 1)}) {
    const cv::Mat b = shifted(a, d.x, d.y);
    const CompareResult strict = compareImages(a, b);
    EXPECT_FALSE(strict.passed) << strict.explanation();
    EXPECT_GT(strict.fraction_over, 0.001);
    CompareOptions o;
    o.shift_radius = 1;
    const CompareResult loose = compareImages(a, b, o);
    EXPECT_TRUE(loose.passed) << loose.explanation();
    EXPECT_EQ(loose.pixels_over, 0) << loose.explanation();
    // The shift only affects the pixel test: the raw differences are unchanged.
    EXPECT_EQ(loose.max_abs_diff, strict.max_abs_diff);
    EXPECT_EQ(loose.rms, strict.rms);
    // Symmetric: swapping the images gives the same answer.
    EXPECT_EQ(compareImages(b, a, o).pixels_over, 0);
    EXPECT_EQ(compareImages(b, a).pixels_over, strict.pixels_over);
  }
}

TEST(ImageCompare, TwoPixelShiftFailsEvenWithShift1) {
  const cv::Mat a = sceneImage();
  CompareOptions o;
  o.shift_radius = 1;
  const CompareResult r = compareImages(a, shifted(a, 2, 0), o);
  EXPECT_FALSE(r.passed);
  EXPECT_GT(r.fraction_over, 0.001);
  EXPECT_NE(r.explanation().find("even with a 1-pixel shift"), std::string::npos);
}

TEST(ImageCompare, ShiftIsTestedBothWays) {
  // A thin one-pixel line present in `a` only: a -> b finds no match for the line's pixels; b -> a
  // matches everywhere (every pixel of b has an equal neighbour in a). A one-way test would pass
  // for one order of the arguments; the symmetric test fails for both.
  cv::Mat a(40, 40, CV_8UC1, cv::Scalar(0));
  const cv::Mat b = a.clone();
  a.col(20).setTo(200);
  CompareOptions o;
  o.shift_radius = 1;
  o.max_fraction = 0.0;
  const CompareResult ab = compareImages(a, b, o), ba = compareImages(b, a, o);
  EXPECT_EQ(ab.pixels_over, 40);
  EXPECT_EQ(ba.pixels_over, 40);
  EXPECT_FALSE(ab.passed);
  EXPECT_FALSE(ba.passed);
}

TEST(ImageCompare, RecolouredRegionFailsAndTheDiffMarksExactlyThatRegion) {
  const cv::Mat a = sceneImage();
  cv::Mat b = a.clone();
  const cv::Rect region(10, 10, 40, 30);  // on the background gradient, clear of the shapes
  b(region).setTo(cv::Scalar(90, 100, 200));
  const CompareResult r = compareImages(a, b);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.pixels_over, region.area());
  EXPECT_DOUBLE_EQ(r.fraction_over, region.area() / 76800.0);
  EXPECT_EQ(r.over_bounds, region);
  ASSERT_EQ(r.failed.size(), 1u);
  EXPECT_NE(r.failed[0].find("pixels over threshold"), std::string::npos);
  // The largest difference is in the red channel at the region's left edge: 200 - 90 = 110.
  EXPECT_EQ(r.max_abs_diff, 110);
  EXPECT_TRUE(region.contains(r.max_abs_diff_at));
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x)
      ASSERT_EQ(isMagenta(r.diff.at<cv::Vec3b>(y, x)), region.contains({x, y})) << x << "," << y;
  const std::string e = r.explanation();
  for (const char* part : {"MISMATCH: 1200 of 76800 pixels (1.562%)", "more than 5", "x 10..49",
                           "y 10..39", "largest difference 110", "failed: pixels over threshold"})
    EXPECT_NE(e.find(part), std::string::npos) << part << "\n" << e;
}

TEST(ImageCompare, SmallDifferencesAreAmplifiedInTheDiffImage) {
  cv::Mat a(20, 20, CV_8UC3, cv::Scalar(100, 100, 100)), b = a.clone();
  b.at<cv::Vec3b>(5, 5) = cv::Vec3b(100, 104, 100);  // within threshold: not magenta, but visible
  CompareOptions o;
  o.diff_when_passed = true;
  const CompareResult r = compareImages(a, b, o);
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.max_abs_diff, 4);
  const cv::Vec3b base = r.diff.at<cv::Vec3b>(0, 0), marked = r.diff.at<cv::Vec3b>(5, 5);
  EXPECT_EQ(base, cv::Vec3b(30, 30, 30));    // grey 100 at 30%
  EXPECT_EQ(marked, cv::Vec3b(30, 70, 30));  // + 10 x 4 in green
}

TEST(ImageCompare, NoiseOfTwoPassesWithThreshold5) {
  cv::Mat a(240, 320, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(a, cv::RNG::UNIFORM, 20, 236);
  cv::Mat noise(a.size(), CV_32SC3), b;
  rng.fill(noise, cv::RNG::UNIFORM, -2, 3);  // integers in -2..2
  cv::Mat a32;
  a.convertTo(a32, CV_32SC3);
  cv::Mat(a32 + noise).convertTo(b, CV_8UC3);
  const CompareResult r = compareImages(a, b);
  EXPECT_TRUE(r.passed) << r.explanation();
  EXPECT_EQ(r.pixels_over, 0);
  EXPECT_EQ(r.max_abs_diff, 2);
  // Uniform on {-2..2}: E[n^2] = (4 + 1 + 0 + 1 + 4) / 5 = 2.
  EXPECT_NEAR(r.rms, std::sqrt(2.0), 0.01);
  // Noise of variance 2 on an image of variance ~3900 lowers SSIM only a little.
  EXPECT_LT(r.ssim, 1.0);
  EXPECT_GT(r.ssim, 0.99);

  CompareOptions strict;
  strict.threshold = 1;  // |n| = 2 in 2/5 of the channels -> most pixels over
  const CompareResult s = compareImages(a, b, strict);
  EXPECT_FALSE(s.passed);
  EXPECT_NEAR(s.fraction_over, 1.0 - std::pow(3.0 / 5.0, 3), 0.01);

  CompareOptions rms_limit;
  rms_limit.max_rms = 1.0;
  const CompareResult q = compareImages(a, b, rms_limit);
  EXPECT_FALSE(q.passed);
  ASSERT_EQ(q.failed.size(), 1u);
  EXPECT_EQ(q.failed[0].rfind("RMS 1.41", 0), 0u) << q.failed[0];
}

TEST(ImageCompare, ThresholdIsInclusive) {
  cv::Mat a(10, 10, CV_8UC1, cv::Scalar(100)), b(10, 10, CV_8UC1, cv::Scalar(105));
  EXPECT_EQ(compareImages(a, b).pixels_over, 0);  // differs by exactly 5: not over 5
  b.at<uchar>(3, 4) = 106;
  CompareOptions o;
  o.max_fraction = 0.0;
  const CompareResult r = compareImages(a, b, o);
  EXPECT_EQ(r.pixels_over, 1);
  EXPECT_EQ(r.max_abs_diff_at, cv::Point(4, 3));
  EXPECT_FALSE(r.passed);
}

TEST(Ssim, OfAnImageWithItselfIsOne) {
  const cv::Mat a = sceneImage();
  EXPECT_DOUBLE_EQ(meanSsim(a, a), 1.0);
  cv::Mat grey;
  cv::cvtColor(a, grey, cv::COLOR_BGR2GRAY);
  EXPECT_DOUBLE_EQ(meanSsim(grey, grey), 1.0);
}

TEST(Ssim, DecreasesWithMoreBlur) {
  const cv::Mat a = sceneImage();
  double previous = meanSsim(a, a);
  for (const double sigma : {0.7, 1.5, 3.0, 6.0}) {
    cv::Mat blurred;
    cv::GaussianBlur(a, blurred, cv::Size(0, 0), sigma);
    const double s = meanSsim(a, blurred);
    EXPECT_LT(s, previous) << "sigma " << sigma;
    EXPECT_GT(s, 0.0);
    previous = s;
  }
  EXPECT_LT(previous, 0.95);  // sigma 6 is a large change
}

TEST(Ssim, OfTwoConstantImagesIsTheLuminanceTerm) {
  // No variance: SSIM = (2 mu_x mu_y + C1) / (mu_x^2 + mu_y^2 + C1) everywhere.
  const cv::Mat a(30, 40, CV_8UC1, cv::Scalar(100)), b(30, 40, CV_8UC1, cv::Scalar(110));
  const double c1 = (0.01 * 255) * (0.01 * 255);
  // The window statistics are float: E[x^2] - E[x]^2 carries about 1e-7 * 110^2 ~ 1e-3 of error
  // against C2 ~ 58, i.e. ~2e-5 relative.
  EXPECT_NEAR(meanSsim(a, b), (2 * 100.0 * 110.0 + c1) / (100.0 * 100 + 110.0 * 110 + c1), 1e-4);
}

// SSIM written out directly: Gaussian-weighted statistics at every window position fully inside
// the image (Wang et al.'s reference, "valid" filtering), in double precision.
double directSsim(const cv::Mat& x8, const cv::Mat& y8) {
  const int half = 5;
  double w[11][11], total = 0;
  for (int i = -half; i <= half; ++i)
    for (int j = -half; j <= half; ++j)
      total += w[i + half][j + half] = std::exp(-(i * i + j * j) / 4.5);
  double sum = 0;
  int count = 0;
  for (int cy = half; cy < x8.rows - half; ++cy) {
    for (int cx = half; cx < x8.cols - half; ++cx) {
      double mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0;
      for (int i = -half; i <= half; ++i) {
        for (int j = -half; j <= half; ++j) {
          const double wk = w[i + half][j + half] / total;
          const double x = x8.at<uchar>(cy + i, cx + j), y = y8.at<uchar>(cy + i, cx + j);
          mx += wk * x;
          my += wk * y;
          sxx += wk * x * x;
          syy += wk * y * y;
          sxy += wk * x * y;
        }
      }
      sxx -= mx * mx;
      syy -= my * my;
      sxy -= mx * my;
      const double c1 = 6.5025, c2 = 58.5225;
      sum += (2 * mx * my + c1) * (2 * sxy + c2) / ((mx * mx + my * my + c1) * (sxx + syy + c2));
      ++count;
    }
  }
  return sum / count;
}

TEST(Ssim, MatchesADirectImplementation) {
  cv::Mat x(90, 31, CV_8UC1), y;  // 90 rows: several of the engine's row bands
  cv::RNG rng(3);
  rng.fill(x, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(x, y, cv::Size(0, 0), 1.0);
  y += cv::Scalar(12);  // and brighter
  const double expected = directSsim(x, y);
  EXPECT_GT(expected, 0.05);
  EXPECT_LT(expected, 0.9);
  // float statistics (OpenCV) against double: agree to about 1e-5 on values of order 1.
  EXPECT_NEAR(meanSsim(x, y), expected, 1e-4);
}

TEST(ImageCompare, MinSsimFailsForABlurredImage) {
  const cv::Mat a = sceneImage();
  cv::Mat blurred;
  cv::GaussianBlur(a, blurred, cv::Size(0, 0), 2.0);
  CompareOptions o;
  o.min_ssim = 0.999;
  o.max_fraction = 1.0;  // only SSIM decides
  const CompareResult r = compareImages(a, blurred, o);
  EXPECT_FALSE(r.passed);
  ASSERT_EQ(r.failed.size(), 1u);
  EXPECT_EQ(r.failed[0].rfind("SSIM 0.", 0), 0u) << r.failed[0];
  EXPECT_NE(r.failed[0].find("< 0.99900"), std::string::npos) << r.failed[0];
  EXPECT_NEAR(r.ssim, meanSsim(a, blurred), 1e-12);
}

TEST(ImageCompare, OpaqueBgraMatchesBgrAndAlphaDifferencesCount) {
  const cv::Mat bgr = sceneImage(64, 48);
  cv::Mat bgra;
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  const CompareResult same = compareImages(bgra, bgr);
  EXPECT_TRUE(same.passed) << same.explanation();
  EXPECT_EQ(same.channels, 4);
  EXPECT_EQ(same.max_abs_diff, 0);
  // Transparent pixels in the BGRA image differ from an (implicitly opaque) BGR image.
  const cv::Rect hole(10, 10, 8, 6);
  std::vector<cv::Mat> planes;
  cv::split(bgra, planes);
  planes[3](hole).setTo(0);
  cv::merge(planes, bgra);
  const CompareResult r = compareImages(bgr, bgra);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.pixels_over, hole.area());
  EXPECT_EQ(r.max_abs_diff, 255);
  EXPECT_EQ(r.over_bounds, hole);
  EXPECT_DOUBLE_EQ(r.ssim, 1.0);  // SSIM is on the colours only
}

void expectInputError(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error, expected one containing \"" << part << "\"";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(ImageCompare, ImagesThatCannotBeComparedAreErrors) {
  const cv::Mat a = sceneImage(), small = sceneImage(160, 120);
  expectInputError([&] { compareImages(a, small); },
                   "image sizes differ: expected is 320x240, actual is 160x120");
  cv::Mat grey;
  cv::cvtColor(a, grey, cv::COLOR_BGR2GRAY);
  expectInputError([&] { compareImages(grey, a); }, "cannot compare a 1-channel image");
  cv::Mat deep;
  a.convertTo(deep, CV_16UC3);
  expectInputError([&] { compareImages(deep, deep); }, "16-bit unsigned, only 8-bit");
  expectInputError([&] { compareImages(cv::Mat(), a); }, "expected: image is empty");
  CompareOptions o;
  o.shift_radius = 2;
  expectInputError([&] { compareImages(a, a, o); }, "shift radius 2");
  o = {};
  o.threshold = 300;
  expectInputError([&] { compareImages(a, a, o); }, "threshold 300");
  o = {};
  o.max_fraction = std::nan("");
  expectInputError([&] { compareImages(a, a, o); }, "max fraction");
}

TEST(ImageCompare, FilesThatCannotBeReadAreErrors) {
  const fs::path dir = testing_common::freshDir("image_compare");
  const cv::Mat a = sceneImage();
  ASSERT_TRUE(cv::imwrite((dir / "a.png").string(), a));
  ASSERT_TRUE(cv::imwrite((dir / "small.png").string(), sceneImage(160, 120)));
  std::ofstream(dir / "garbage.png") << "this is not a PNG file at all";
  std::vector<unsigned char> png;
  cv::imencode(".png", a, png);
  std::ofstream(dir / "truncated.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()),
             static_cast<std::streamsize>(png.size() / 3));
  std::ofstream(dir / "empty.png").close();
  png[png.size() / 2] ^= 0x10;  // one flipped bit in the image data
  std::ofstream(dir / "flipped.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));

  EXPECT_TRUE(compareImageFiles(dir / "a.png", dir / "a.png").passed);
  expectInputError([&] { compareImageFiles(dir / "a.png", dir / "missing.png"); },
                   "missing.png: file not found");
  expectInputError([&] { compareImageFiles(dir / "garbage.png", dir / "a.png"); },
                   "garbage.png: not a readable image");
  expectInputError([&] { compareImageFiles(dir / "a.png", dir / "truncated.png"); },
                   "truncated.png: truncated PNG");
  expectInputError([&] { compareImageFiles(dir / "a.png", dir / "flipped.png"); },
                   "flipped.png: corrupt PNG (bad CRC");
  expectInputError([&] { compareImageFiles(dir / "empty.png", dir / "a.png"); },
                   "empty.png: empty file");
  expectInputError([&] { compareImageFiles(dir, dir / "a.png"); }, "is a folder");
  expectInputError([&] { compareImageFiles(dir / "a.png", dir / "small.png"); },
                   "image sizes differ: a.png is 320x240, small.png is 160x120");
  fs::remove_all(dir);
}

// Its speed is measured by BM_CompareImages720p (bench/image_compare_bench.cpp), not here.
TEST(ImageCompare, A720pShiftedImageWithSsimAndDiffPasses) {
  const cv::Mat a = sceneImage(1280, 720);
  const cv::Mat b = shifted(a, 1, 0);
  CompareOptions o;
  o.shift_radius = 1;
  o.min_ssim = 0.5;
  o.diff_when_passed = true;  // the whole job, diff image included
  const CompareResult r = compareImages(a, b, o);
  EXPECT_TRUE(r.passed) << r.explanation();
  EXPECT_EQ(r.pixels_over, 0);
  EXPECT_FALSE(r.diff.empty());
}

}  // namespace
}  // namespace render
