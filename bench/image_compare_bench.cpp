// The golden-image comparison at 1280x720 with a 1-pixel shift search, SSIM and the diff image:
// the cost a golden test pays per image (render/image_compare.h). OpenCV on one thread, so the
// figure is per core.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "render/image_compare.h"

namespace {

cv::Mat testImage(int width, int height) {
  cv::Mat m(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(40 + 150 * x / width),
                                        static_cast<uchar>(60 + 120 * y / height), 90);
  cv::circle(m, cv::Point(width / 3, height / 2), height / 4, cv::Scalar(30, 200, 230), cv::FILLED,
             cv::LINE_AA);
  cv::line(m, cv::Point(20, height - 20), cv::Point(width - 20, 30), cv::Scalar(220, 220, 220), 6,
           cv::LINE_AA);
  return m;
}

void BM_CompareImages720p(benchmark::State& state) {
  const cv::Mat a = testImage(1280, 720);
  cv::Mat b;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, 1, 0, 1, 0);
  cv::warpAffine(a, b, M, a.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  render::CompareOptions o;
  o.shift_radius = 1;
  o.min_ssim = 0.5;
  o.diff_when_passed = true;
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  for (auto _ : state) benchmark::DoNotOptimize(render::compareImages(a, b, o));
  cv::setNumThreads(threads);
}
BENCHMARK(BM_CompareImages720p)->Unit(benchmark::kMillisecond);

}  // namespace
