// Overlays: 2-D annotations drawn with OpenCV on a rendered image (cv::Mat BGR or BGRA, 8-bit),
// Hershey fonts, no display needed. Every function takes an OverlayStyle whose scale multiplies
// font sizes, line widths and margins, so a figure rendered at print resolution (e.g. scale 2)
// keeps its proportions. Panels are light, slightly translucent boxes so they read over any
// background.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "render/colormap.h"

namespace render {

struct OverlayStyle {
  double scale = 1.0;
  cv::Scalar text{25, 25, 25, 255};      // BGR(A)
  cv::Scalar panel{255, 255, 255, 255};  // panel fill
  double panel_opacity = 0.82;
  int font = 0;  // cv::FONT_HERSHEY_SIMPLEX
};

// A length of v pixels at the style's scale, at least 1 (line widths, margins, offsets).
int stylePixels(const OverlayStyle& style, double v);
// Text with its baseline starting at `at`, in the style's font and colour, font size × scale.
void drawText(cv::Mat& image, const std::string& text, cv::Point at, double size,
              const OverlayStyle& style, int thickness = 1);
// The size of drawText's text (baseline: the descent below it, may be null).
cv::Size textSize(const std::string& text, double size, const OverlayStyle& style,
                  int thickness = 1, int* baseline = nullptr);

// RGB in [0, 1] -> OpenCV BGR(A) scalar.
cv::Scalar toScalar(const Eigen::Vector3f& rgb);
// Short number text: 3 significant digits, scientific below 1e-3 or above 1e4 ("1.23e-05").
std::string formatNumber(double value);

// Title at the top left; returns the box it occupies.
cv::Rect drawTitle(cv::Mat& image, const std::string& title, const OverlayStyle& style = {});
// A panel of "label  value" rows at top_left; returns its box.
cv::Rect drawLabelledValues(cv::Mat& image, cv::Point top_left,
                            const std::vector<std::pair<std::string, std::string>>& rows,
                            const OverlayStyle& style = {});

struct LegendEntry {
  std::string label;
  Eigen::Vector3f color;
};
// A panel of colour swatches with labels at top_left; returns its box.
cv::Rect drawLegend(cv::Mat& image, cv::Point top_left, const std::vector<LegendEntry>& entries,
                    const OverlayStyle& style = {});

struct ScaleBar {
  int pixels = 0;     // the bar's length on screen
  std::string label;  // what that length stands for, e.g. "5 cm = 0.42 cost/m"
};
// A panel of horizontal scale bars (end ticks) with their labels on the right; returns its box.
// Bars are drawn in the style's text colour, at least 2 pixels long.
cv::Rect drawScaleBars(cv::Mat& image, cv::Point top_left, const std::vector<ScaleBar>& bars,
                       const OverlayStyle& style = {});

// A vertical colour bar filling bar (max at the top), tick labels for min, max (and 0 for a
// diverging map that spans it) on its right, the label above it.
void drawColorbar(cv::Mat& image, cv::Rect bar, const Colormap& colormap, const std::string& label,
                  const OverlayStyle& style = {});

struct PlotSeries {
  std::string name;
  Eigen::Vector3f color;
  std::vector<double> y;  // y[i] at x = i
};
struct PlotOptions {
  std::string title;
  bool log_y = true;       // non-positive values are left out on a log axis
  double marker_x = -1;    // vertical marker at this x (negative: none)
  int x_count = 0;         // x axis spans [0, x_count - 1] (0: the longest series)
  double max_decades = 6;  // log axis: at most this many decades below the largest value
};
// An inset line plot inside box (panel, axes, y range labels, one polyline per series, marker).
void drawInsetPlot(cv::Mat& image, cv::Rect box, const std::vector<PlotSeries>& series,
                   const PlotOptions& options, const OverlayStyle& style = {});

}  // namespace render
