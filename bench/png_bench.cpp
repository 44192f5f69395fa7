// Writing a figure as PNG: render/png_codec.h (libpng:1) against OpenCV's own writer (libpng:0,
// the reference in the same run: zlib level 1 too, with the Sub filter), on a figure of the golden
// set scaled to 1280x720. Reading it back: the same pair.
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "render/png_codec.h"

namespace {

const cv::Mat& figure() {
  static const cv::Mat image = [] {
    const cv::Mat golden = cv::imread(
        std::string(AUGSCOPE_SOURCE_DIR) + "/tests/golden/expected/objectives_draped.png",
        cv::IMREAD_UNCHANGED);
    cv::Mat scaled;
    cv::resize(golden, scaled, cv::Size(1280, 720), 0, 0, cv::INTER_NEAREST);
    return scaled;
  }();
  return image;
}

void BM_EncodePng(benchmark::State& state) {
  const bool libpng = state.range(0) == 1;
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::vector<unsigned char> png;
    if (libpng) {
      png = render::encodePng(figure());
    } else {
      cv::imencode(".png", figure(), png);
    }
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePng)->ArgName("libpng")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_DecodePng(benchmark::State& state) {
  const bool libpng = state.range(0) == 1;
  std::vector<unsigned char> png;
  cv::imencode(".png", figure(), png);
  for (auto _ : state) {
    const cv::Mat image = libpng ? render::decodePng(png) : cv::imdecode(png, cv::IMREAD_UNCHANGED);
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_DecodePng)->ArgName("libpng")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
