// How much two images of the same size differ, for tests that compare renders, screenshots and
// decoded video frames.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace testing_common {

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
