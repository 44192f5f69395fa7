// How much two images of the same size differ, and how many pixels have a colour, for tests that
// compare renders, screenshots and decoded video frames.
#pragma once

#include <cstdlib>
#include <opencv2/core.hpp>
#include <vector>

namespace testing_common {

// Pixels of a BGR or BGRA image (or a region of one) within `tolerance` per channel of an RGB
// colour; alpha is not looked at.
inline int countColor(const cv::Mat& bgr, const cv::Vec3i& rgb, int tolerance = 12) {
  CV_Assert(bgr.depth() == CV_8U && (bgr.channels() == 3 || bgr.channels() == 4));
  const int channels = bgr.channels();
  int n = 0;
  for (int v = 0; v < bgr.rows; ++v) {
    const unsigned char* row = bgr.ptr<unsigned char>(v);
    for (int u = 0; u < bgr.cols; ++u) {
      const unsigned char* p = row + u * channels;
      n += std::abs(p[2] - rgb[0]) <= tolerance && std::abs(p[1] - rgb[1]) <= tolerance &&
           std::abs(p[0] - rgb[2]) <= tolerance;
    }
  }
  return n;
}

// Fraction of pixels whose largest channel difference exceeds `threshold`.
inline double differingFraction(const cv::Mat& a, const cv::Mat& b, int threshold = 24) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  cv::Mat channel_max = cv::Mat::zeros(diff.size(), CV_8U);
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  for (const cv::Mat& c : channels) channel_max = cv::max(channel_max, c);
  return cv::countNonZero(channel_max > threshold) / double(diff.total());
}

}  // namespace testing_common
