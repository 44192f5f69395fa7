// Colormaps and colour helpers, and overlays drawn on real images (pixels checked).
#include "render/colormap.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "render/overlay.h"

namespace render {
namespace {

TEST(Colormap, DivergingIsWhiteAtZeroRedBelowBlueAbove) {
  const Colormap cmap{ColormapKind::kDiverging, -0.1, 0.3};
  const Eigen::Vector3f zero = cmap(0.0), neg = cmap(-0.1), pos = cmap(0.3);
  EXPECT_NEAR(zero.x(), 0xf7 / 255.0, 1e-6);
  EXPECT_NEAR(zero.y(), 0xf7 / 255.0, 1e-6);
  EXPECT_NEAR(zero.z(), 0xf7 / 255.0, 1e-6);
  EXPECT_GT(neg.x(), neg.z() + 0.2);
  EXPECT_GT(pos.z(), pos.x() + 0.3);  // dark blue #053061
  // Symmetric about zero: -0.1 and +0.1 sit at the same distance from the centre.
  EXPECT_NEAR(cmap.position(-0.1) - 0.5, 0.5 - cmap.position(0.1), 1e-12);
  EXPECT_NEAR(cmap.position(0.3), 1.0, 1e-12);
  EXPECT_NEAR(cmap.position(10.0), 1.0, 1e-12);  // clamped
  // The ends are the ColorBrewer ends.
  EXPECT_TRUE(rampColor(ColormapKind::kDiverging, 0).isApprox(hexColor("#67001f")));
  EXPECT_TRUE(rampColor(ColormapKind::kDiverging, 1).isApprox(hexColor("#053061")));
}

TEST(Colormap, SequentialIsViridisLikeAndMonotoneInLightness) {
  const Colormap cmap{ColormapKind::kSequential, 2.0, 4.0};
  EXPECT_TRUE(cmap(2.0).isApprox(hexColor("#440154")));
  EXPECT_TRUE(cmap(4.0).isApprox(hexColor("#fde725")));
  EXPECT_TRUE(cmap(1.0).isApprox(hexColor("#440154")));  // below range clamps
  double last = -1;
  for (int i = 0; i <= 20; ++i) {
    const Eigen::Vector3f c = cmap(2.0 + 0.1 * i);
    const double luma = 0.299 * c.x() + 0.587 * c.y() + 0.114 * c.z();
    EXPECT_GT(luma, last);
    last = luma;
  }
}

TEST(Colormap, HexAndInterpolation) {
  const Eigen::Vector3f first = hexColor("#000099"), last = hexColor("5555ff");
  EXPECT_TRUE(first.isApprox(Eigen::Vector3f(0, 0, 0.6f)));
  EXPECT_TRUE(last.isApprox(Eigen::Vector3f(1 / 3.0f, 1 / 3.0f, 1.0f)));
  const Eigen::Vector3f mid = lerpColor(first, last, 0.5);
  EXPECT_NEAR(mid.z(), 0.8f, 1e-6);
  const std::vector<Eigen::Vector3f> seq = colorSequence(first, last, 5);
  ASSERT_EQ(seq.size(), 5u);
  EXPECT_TRUE(seq.front().isApprox(first));
  EXPECT_TRUE(seq.back().isApprox(last));
  EXPECT_TRUE(seq[2].isApprox(mid));
  EXPECT_THROW(hexColor("#12345"), std::invalid_argument);
  EXPECT_THROW(hexColor("#12345g"), std::invalid_argument);
}

TEST(Overlay, NumberFormatting) {
  EXPECT_EQ(formatNumber(0.0), "0");
  EXPECT_EQ(formatNumber(0.1234), "0.123");
  EXPECT_EQ(formatNumber(12.5), "12.5");
  EXPECT_EQ(formatNumber(1.5e-5), "1.50e-05");
  EXPECT_EQ(formatNumber(-25000), "-2.50e+04");
}

int darkPixels(const cv::Mat& img, cv::Rect r) {
  cv::Mat grey;
  cv::cvtColor(img(r), grey, cv::COLOR_BGR2GRAY);
  return cv::countNonZero(grey < 100);
}

TEST(Overlay, TitleValuesAndLegendDrawInsideTheirBoxes) {
  cv::Mat img(360, 640, CV_8UC3, cv::Scalar(90, 140, 200));
  const cv::Rect title = drawTitle(img, "step 12 / 40  phase: project");
  EXPECT_GT(darkPixels(img, title), 50);
  const cv::Rect values =
      drawLabelledValues(img, {10, 60}, {{"bbox", "0.012"}, {"occupancy", "3.4"}});
  EXPECT_GT(values.height, 30);
  EXPECT_GT(darkPixels(img, values), 40);
  const cv::Rect legend =
      drawLegend(img, {400, 60}, {{"bbox", {1, 0, 0}}, {"occupancy", {0, 0.6f, 0}}});
  // The first swatch is pure red somewhere inside the legend's left part.
  const cv::Mat left = img(cv::Rect(legend.x, legend.y, 30, legend.height));
  cv::Mat red;
  cv::inRange(left, cv::Scalar(0, 0, 250), cv::Scalar(5, 5, 255), red);
  EXPECT_GT(cv::countNonZero(red), 50);
  // Outside the boxes the image is untouched.
  EXPECT_EQ(img.at<cv::Vec3b>(350, 630), cv::Vec3b(90, 140, 200));
}

TEST(Overlay, ColorbarRunsFromMinAtTheBottomToMaxAtTheTop) {
  cv::Mat img(300, 200, CV_8UC3, cv::Scalar(255, 255, 255));
  const Colormap cmap{ColormapKind::kDiverging, -0.05, 0.05};
  const cv::Rect bar(20, 40, 20, 200);
  drawColorbar(img, bar, cmap, "SDF [m]");
  const cv::Vec3b top = img.at<cv::Vec3b>(bar.y + 3, bar.x + 10);
  const cv::Vec3b bottom = img.at<cv::Vec3b>(bar.y + bar.height - 4, bar.x + 10);
  const cv::Vec3b middle = img.at<cv::Vec3b>(bar.y + bar.height / 2, bar.x + 10);
  EXPECT_GT(top[0], top[2] + 70);        // dark blue at max
  EXPECT_GT(bottom[2], bottom[0] + 60);  // dark red at min
  EXPECT_GT(middle[0], 200);             // near white at zero
  EXPECT_GT(middle[2], 200);
}

TEST(Overlay, InsetPlotDrawsSeriesAndMarker) {
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<double> falling, flat;
  for (int i = 0; i < 30; ++i) {
    falling.push_back(std::pow(10.0, -i / 10.0));
    flat.push_back(i == 5 ? 0.0 : 0.05);  // a zero is left out on a log axis
  }
  PlotOptions options;
  options.title = "cost per step";
  options.marker_x = 15;
  drawInsetPlot(img, {10, 10, 300, 220}, {{"a", {0, 0, 1}, falling}, {"b", {0, 0.7f, 0}, flat}},
                options);
  cv::Mat blue, green, marker;
  cv::inRange(img, cv::Scalar(150, 0, 0), cv::Scalar(255, 90, 90), blue);
  cv::inRange(img, cv::Scalar(0, 120, 0), cv::Scalar(90, 255, 90), green);
  cv::inRange(img, cv::Scalar(20, 20, 160), cv::Scalar(90, 90, 255), marker);
  EXPECT_GT(cv::countNonZero(blue), 150);
  EXPECT_GT(cv::countNonZero(green), 150);
  EXPECT_GT(cv::countNonZero(marker), 100);
  // The falling series starts high on the left and ends low on the right.
  int first_row = -1, last_row = -1;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < 80; ++c) {
      if (blue.at<uchar>(r, c) && first_row < 0) first_row = r;
    }
  }
  for (int r = img.rows - 1; r >= 0; --r) {
    for (int c = 240; c < 310; ++c) {
      if (blue.at<uchar>(r, c) && last_row < 0) last_row = r;
    }
  }
  ASSERT_GE(first_row, 0);
  ASSERT_GE(last_row, 0);
  EXPECT_LT(first_row, last_row - 100);
}

}  // namespace
}  // namespace render
