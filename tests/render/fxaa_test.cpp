// FXAA (render/fxaa.h) against the exact pixel coverage of shapes with known outlines: the oracle
// is each pixel's covered area by 16×16 supersampling, not the smoothing itself.
#include "render/fxaa.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <opencv2/core/utility.hpp>

namespace {

using Inside = std::function<bool(double x, double y)>;  // pixel centres at integer coordinates

// Hard-edged image (the pixel centre decides, as a single-sample rasterizer does) and the exact
// coverage of the same shape.
struct Shape {
  cv::Mat hard;      // CV_8UC4: shape black on white, opaque
  cv::Mat coverage;  // CV_64F in [0, 1]
};

Shape drawShape(int w, int h, const Inside& inside) {
  Shape s{cv::Mat(h, w, CV_8UC4), cv::Mat(h, w, CV_64F)};
  constexpr int kSub = 16;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int covered = 0;
      for (int i = 0; i < kSub; ++i) {
        for (int j = 0; j < kSub; ++j) {
          covered += inside(x - 0.5 + (i + 0.5) / kSub, y - 0.5 + (j + 0.5) / kSub);
        }
      }
      s.coverage.at<double>(y, x) = double(covered) / (kSub * kSub);
      const uchar v = inside(x, y) ? 0 : 255;
      s.hard.at<cv::Vec4b>(y, x) = {v, v, v, 255};
    }
  }
  return s;
}

// Mean |grey − (1 − coverage)| over the pixels the outline crosses (partly covered), and how many.
std::pair<double, int> edgeError(const cv::Mat& image, const cv::Mat& coverage) {
  double sum = 0;
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const double c = coverage.at<double>(y, x);
      if (c <= 0.02 || c >= 0.98) continue;
      sum += std::abs(image.at<cv::Vec4b>(y, x)[1] / 255.0 - (1 - c));
      ++n;
    }
  }
  return {n ? sum / n : 0, n};
}

const Eigen::Vector3f kWhite(1, 1, 1);

TEST(Fxaa, BringsSlantedEdgesTowardTheirExactCoverage) {
  const std::vector<std::pair<const char*, Inside>> shapes = {
      {"disc", [](double x, double y) { return std::hypot(x - 80, y - 60) < 41.3; }},
      {"shallow slope", [](double x, double y) { return y > 40 + 0.13 * x; }},
      {"steep slope", [](double x, double y) { return x > 30 + 0.21 * y; }},
      {"thin bar", [](double x, double y) { return std::abs(y - 0.31 * x - 50) < 3.2; }}};
  for (const auto& [name, inside] : shapes) {
    const Shape s = drawShape(160, 120, inside);
    cv::Mat smoothed = s.hard.clone();
    render::smoothEdges(smoothed, kWhite);
    const auto [raw_error, n] = edgeError(s.hard, s.coverage);
    const auto [fxaa_error, n2] = edgeError(smoothed, s.coverage);
    ASSERT_GE(n, 100) << name;  // the outline crosses at least this many pixels
    // A staircase is off by about a quarter of a pixel's range on average; the ramp by 0.04–0.08.
    EXPECT_LT(fxaa_error, 0.45 * raw_error) << name << ": raw " << raw_error << ", fxaa "
                                            << fxaa_error << " over " << n2 << " edge pixels";
    // Far from the outline nothing changes.
    int far_changed = 0, far = 0;
    for (int y = 0; y < s.hard.rows; ++y) {
      for (int x = 0; x < s.hard.cols; ++x) {
        bool near = false;
        for (int dy = -2; dy <= 2 && !near; ++dy) {
          for (int dx = -2; dx <= 2 && !near; ++dx) {
            const int yy = std::clamp(y + dy, 0, s.hard.rows - 1);
            const int xx = std::clamp(x + dx, 0, s.hard.cols - 1);
            const double c = s.coverage.at<double>(yy, xx);
            near = c > 0 && c < 1;
          }
        }
        if (near) continue;
        ++far;
        far_changed += smoothed.at<cv::Vec4b>(y, x) != s.hard.at<cv::Vec4b>(y, x);
      }
    }
    EXPECT_GE(far, 5000) << name;
    EXPECT_EQ(far_changed, 0) << name;
  }
}

TEST(Fxaa, LeavesFlatAndLowContrastImagesAlone) {
  cv::Mat flat(90, 120, CV_8UC4, cv::Scalar(40, 120, 200, 255));
  cv::Mat before = flat.clone();
  render::smoothEdges(flat, kWhite);
  EXPECT_EQ(cv::norm(flat, before, cv::NORM_INF), 0);
  // A gentle gradient (as the SDF slice's colormap) stays below the contrast threshold.
  cv::Mat ramp(90, 120, CV_8UC4);
  for (int y = 0; y < ramp.rows; ++y) {
    for (int x = 0; x < ramp.cols; ++x) ramp.at<cv::Vec4b>(y, x) = {uchar(x), uchar(x), 90, 255};
  }
  before = ramp.clone();
  render::smoothEdges(ramp, kWhite);
  EXPECT_EQ(cv::norm(ramp, before, cv::NORM_INF), 0);
}

TEST(Fxaa, FindsEdgesAgainstATransparentBackgroundAsSeenOverIt) {
  // A black disc drawn over (0,0,0,0) is premultiplied black on transparent: only the background
  // colour the luma assumes makes its outline an edge.
  const Shape s =
      drawShape(120, 120, [](double x, double y) { return std::hypot(x - 60, y - 60) < 33.7; });
  cv::Mat premultiplied(s.hard.size(), CV_8UC4);
  for (int y = 0; y < s.hard.rows; ++y) {
    for (int x = 0; x < s.hard.cols; ++x) {
      const bool in = s.hard.at<cv::Vec4b>(y, x)[0] == 0;
      premultiplied.at<cv::Vec4b>(y, x) = {0, 0, 0, uchar(in ? 255 : 0)};
    }
  }
  cv::Mat over_white = premultiplied.clone(), over_black = premultiplied.clone();
  render::smoothEdges(over_white, kWhite);
  render::smoothEdges(over_black, Eigen::Vector3f::Zero());
  int partial = 0;
  double error = 0;
  for (int y = 0; y < s.hard.rows; ++y) {
    for (int x = 0; x < s.hard.cols; ++x) {
      const double c = s.coverage.at<double>(y, x);
      if (c <= 0.02 || c >= 0.98) continue;
      ++partial;
      error += std::abs(over_white.at<cv::Vec4b>(y, x)[3] / 255.0 - c);
    }
  }
  ASSERT_GE(partial, 100);
  const auto [raw_error, n] = edgeError(s.hard, s.coverage);
  EXPECT_LT(error / partial, 0.6 * raw_error);  // alpha follows the coverage as grey did above
  EXPECT_EQ(cv::norm(over_black, premultiplied, cv::NORM_INF), 0);  // black on black: no edge
}

TEST(Fxaa, GivesTheSameBytesInSequenceAndOnThreads) {
  const Shape s = drawShape(300, 200, [](double x, double y) {
    return std::hypot(x - 150, y - 100) < 77.7 && std::abs(x - 0.4 * y - 90) > 6;
  });
  std::vector<cv::Mat> out;
  for (int n : {0, -1}) {  // OpenCV: 0 runs the rows in sequence, -1 on its default thread pool
    cv::setNumThreads(n);
    cv::Mat image = s.hard.clone();
    render::smoothEdges(image, kWhite);
    out.push_back(image);
  }
  EXPECT_GT(cv::norm(out[0], s.hard, cv::NORM_L1), 0);
  EXPECT_EQ(cv::norm(out[0], out[1], cv::NORM_INF), 0);
}

}  // namespace
