#include "render/histogram.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace render {
namespace {

// Position of a value on the axis in [0, 1] (unclamped).
double axisPosition(const HistogramAxis& a, double v) {
  if (a.log) {
    if (v <= 0) return -1;
    return (std::log10(v) - std::log10(a.lo)) / (std::log10(a.hi) - std::log10(a.lo));
  }
  return (v - a.lo) / (a.hi - a.lo);
}

std::string tickText(double v) {
  char buf[32];
  if (v != 0 && (std::abs(v) < 0.01 || std::abs(v) >= 1e4))
    std::snprintf(buf, sizeof buf, "%.0e", v);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Ticks: decades on a log axis, about six round steps on a linear one.
std::vector<double> ticks(const HistogramAxis& a) {
  std::vector<double> t;
  if (a.log) {
    for (double d = std::ceil(std::log10(a.lo) - 1e-9); d <= std::log10(a.hi) + 1e-9; d += 1)
      t.push_back(std::pow(10.0, d));
  } else {
    const double raw = (a.hi - a.lo) / 6;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
    for (double v = std::ceil(a.lo / step) * step; v <= a.hi + 1e-12; v += step) t.push_back(v);
  }
  return t;
}

cv::Scalar bgr(const Eigen::Vector3f& c) {
  return cv::Scalar(255 * c.z(), 255 * c.y(), 255 * c.x());
}

}  // namespace

int histogramBin(const HistogramAxis& axis, double value) {
  const double u = axisPosition(axis, value);
  if (!(u > 0)) return 0;  // below lo, non-positive on a log axis, NaN
  return std::min(axis.bins - 1, static_cast<int>(u * axis.bins));
}

std::vector<int> histogramCounts(const HistogramAxis& axis, const std::vector<double>& values) {
  std::vector<int> counts(axis.bins, 0);
  for (double v : values) ++counts[histogramBin(axis, v)];
  return counts;
}

cv::Mat drawHistograms(const std::string& title, const std::vector<HistogramSeries>& series,
                       const HistogramAxis& axis, int width, int panel_height,
                       const OverlayStyle& s) {
  const int margin_l = stylePixels(s, 70), margin_r = stylePixels(s, 45), top = stylePixels(s, 50),
            gap = stylePixels(s, 12);
  const int axis_h = stylePixels(s, 60);
  const int n = static_cast<int>(series.size());
  const int height = top + n * (panel_height + gap) + axis_h;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  drawText(image, title, cv::Point(stylePixels(s, 10), stylePixels(s, 32)), 0.75, s, 2);

  // One y scale for all panels: the largest share of any bin.
  double max_share = 0;
  std::vector<std::vector<int>> counts;
  for (const HistogramSeries& h : series) {
    counts.push_back(histogramCounts(axis, h.values));
    for (int c : counts.back())
      if (!h.values.empty()) max_share = std::max(max_share, double(c) / h.values.size());
  }
  max_share = max_share > 0 ? std::min(1.0, std::ceil(max_share * 10 + 1e-9) / 10) : 1;

  const int plot_w = width - margin_l - margin_r;
  const auto xAt = [&](double u) { return margin_l + static_cast<int>(std::lround(u * plot_w)); };
  const cv::Scalar axis_color(90, 90, 90), grid(225, 225, 225);
  for (int p = 0; p < n; ++p) {
    const HistogramSeries& h = series[p];
    const int y0 = top + p * (panel_height + gap);
    const int title_h = stylePixels(s, 20);
    const int plot_top = y0 + title_h, plot_bottom = y0 + panel_height;
    const int plot_h = plot_bottom - plot_top;
    drawText(image, h.title, cv::Point(margin_l, y0 + stylePixels(s, 14)), 0.5, s, 1);
    // y grid and labels: 0 and the shared maximum.
    for (double f : {0.0, 0.5, 1.0}) {
      const int y = plot_bottom - static_cast<int>(std::lround(f * plot_h));
      cv::line(image, {margin_l, y}, {margin_l + plot_w, y}, grid, stylePixels(s, 1));
      const std::string label = tickText(f * max_share);
      drawText(image, label,
               cv::Point(margin_l - stylePixels(s, 8) - textSize(label, 0.4, s).width,
                         y + stylePixels(s, 4)),
               0.4, s);
    }
    for (double t : ticks(axis))
      cv::line(image, {xAt(axisPosition(axis, t)), plot_top},
               {xAt(axisPosition(axis, t)), plot_bottom}, grid, stylePixels(s, 1));
    if (!h.values.empty()) {
      for (int b = 0; b < axis.bins; ++b) {
        const double share = double(counts[p][b]) / h.values.size();
        if (share <= 0) continue;
        const int bar_h = std::max(1, static_cast<int>(std::lround(share / max_share * plot_h)));
        const cv::Rect bar(cv::Point(xAt(double(b) / axis.bins) + 1, plot_bottom - bar_h),
                           cv::Point(xAt(double(b + 1) / axis.bins) - 1, plot_bottom));
        cv::rectangle(image, bar, bgr(h.color), cv::FILLED);
      }
    }
    for (const HistogramAxis::Marker& m : axis.markers) {
      const int x = xAt(std::clamp(axisPosition(axis, m.value), 0.0, 1.0));
      for (int y = plot_top; y < plot_bottom; y += stylePixels(s, 8))
        cv::line(image, {x, y}, {x, std::min(plot_bottom, y + stylePixels(s, 4))},
                 cv::Scalar(40, 40, 200), stylePixels(s, 2));
      if (p == 0)
        drawText(image, m.label, cv::Point(x + stylePixels(s, 4), plot_top + stylePixels(s, 12)),
                 0.4, s);
    }
    cv::line(image, {margin_l, plot_bottom}, {margin_l + plot_w, plot_bottom}, axis_color,
             stylePixels(s, 1));
    cv::line(image, {margin_l, plot_top}, {margin_l, plot_bottom}, axis_color, stylePixels(s, 1));
  }

  // The shared x axis under the last panel.
  const int ya = top + n * (panel_height + gap) - gap;
  for (double t : ticks(axis)) {
    const int x = xAt(axisPosition(axis, t));
    cv::line(image, {x, ya}, {x, ya + stylePixels(s, 6)}, axis_color, stylePixels(s, 1));
    std::string label = tickText(t * axis.tick_scale);
    if (std::abs(t - axis.lo) < 1e-12 * std::max(1.0, std::abs(axis.lo))) label = "<=" + label;
    if (std::abs(t - axis.hi) < 1e-12 * std::max(1.0, std::abs(axis.hi))) label = ">=" + label;
    drawText(image, label,
             cv::Point(x - textSize(label, 0.45, s).width / 2, ya + stylePixels(s, 22)), 0.45, s);
  }
  drawText(image, axis.label,
           cv::Point(margin_l + plot_w / 2 - textSize(axis.label, 0.5, s).width / 2,
                     ya + stylePixels(s, 48)),
           0.5, s);
  return image;
}

}  // namespace render
