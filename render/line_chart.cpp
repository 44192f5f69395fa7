#include "render/line_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace render {
namespace {

std::string tickText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// The y range of a panel (see the header comment).
std::pair<double, double> yRange(const LinePanel& panel) {
  if (panel.y_lo < panel.y_hi) return {panel.y_lo, panel.y_hi};
  double lo = INFINITY, hi = -INFINITY;
  for (const LineSeries& s : panel.series)
    for (const auto* values : {&s.y, &s.lo, &s.hi})
      for (const double v : *values) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  if (!(lo <= hi)) return {0, 1};
  const double pad = std::max(0.05 * (hi - lo), 0.01);
  return {std::max(std::floor((lo - pad) / 0.05) * 0.05, panel.y_floor),
          std::min(std::ceil((hi + pad) / 0.05) * 0.05, panel.y_ceiling)};
}

}  // namespace

cv::Mat drawLineCharts(const std::string& title, const std::vector<LinePanel>& panels,
                       const std::string& x_label, int panel_width, int panel_height,
                       const OverlayStyle& style) {
  const int margin = stylePixels(style, 16), left = stylePixels(style, 58),
            title_h = stylePixels(style, 40), axis_h = stylePixels(style, 54),
            legend_h = stylePixels(style, 34);
  const int width = margin + int(panels.size()) * (left + panel_width + margin);
  const int height = title_h + stylePixels(style, 24) + panel_height + axis_h + legend_h;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  drawText(image, title, {margin, title_h - stylePixels(style, 12)}, 0.7, style, 2);
  const cv::Scalar frame(90, 90, 90), grid(225, 225, 225);
  for (size_t p = 0; p < panels.size(); ++p) {
    const LinePanel& panel = panels[p];
    const int x0 = margin + int(p) * (left + panel_width + margin) + left;
    const int y0 = title_h + stylePixels(style, 24);
    drawText(image, panel.title, {x0, y0 - stylePixels(style, 8)}, 0.55, style, 1);
    const std::pair<double, double> range = yRange(panel);
    const double lo = range.first, hi = range.second;
    std::vector<double> xs = panel.series.empty() ? std::vector<double>{} : panel.series[0].x;
    const double x_lo = xs.empty() ? 1 : std::log2(xs.front()),
                 x_hi = xs.empty() ? 2 : std::log2(xs.back());
    const int inset = stylePixels(style, 20);
    auto px = [&](double x) {
      const double t = x_hi > x_lo ? (std::log2(x) - x_lo) / (x_hi - x_lo) : 0.5;
      return x0 + inset + int(std::lround(t * (panel_width - 2 * inset)));
    };
    auto py = [&](double y) {
      const double t = std::clamp((y - lo) / (hi - lo), 0.0, 1.0);
      return y0 + panel_height - int(std::lround(t * panel_height));
    };
    // Grid and y ticks every 0.05 (0.1 when that is more than 10 lines).
    const double step = (hi - lo) / 0.05 > 10 ? 0.1 : 0.05;
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9; v += step) {
      cv::line(image, {x0, py(v)}, {x0 + panel_width, py(v)}, grid, 1);
      const cv::Size s = textSize(tickText(v), 0.4, style);
      drawText(image, tickText(v), {x0 - s.width - stylePixels(style, 6), py(v) + s.height / 2},
               0.4, style);
    }
    for (const double x : xs) {
      cv::line(image, {px(x), y0}, {px(x), y0 + panel_height}, grid, 1);
      const std::string t = std::to_string(int(std::lround(x)));
      const cv::Size s = textSize(t, 0.4, style);
      drawText(image, t, {px(x) - s.width / 2, y0 + panel_height + stylePixels(style, 18)}, 0.4,
               style);
    }
    // Bands first (blended), then lines and dots on top.
    cv::Mat bands = image.clone();
    for (const LineSeries& s : panel.series) {
      if (s.lo.size() != s.x.size() || s.hi.size() != s.x.size() || s.x.empty()) continue;
      std::vector<cv::Point> polygon;
      for (size_t i = 0; i < s.x.size(); ++i) polygon.push_back({px(s.x[i]), py(s.hi[i])});
      for (size_t i = s.x.size(); i-- > 0;) polygon.push_back({px(s.x[i]), py(s.lo[i])});
      cv::fillPoly(bands, std::vector<std::vector<cv::Point>>{polygon}, toScalar(s.color),
                   cv::LINE_AA);
    }
    cv::addWeighted(bands, 0.18, image, 0.82, 0, image);
    for (const LineSeries& s : panel.series) {
      const cv::Scalar c = toScalar(s.color);
      for (size_t i = 0; i + 1 < s.x.size(); ++i)
        cv::line(image, {px(s.x[i]), py(s.y[i])}, {px(s.x[i + 1]), py(s.y[i + 1])}, c,
                 stylePixels(style, 2), cv::LINE_AA);
      for (size_t i = 0; i < s.x.size(); ++i)
        cv::circle(image, {px(s.x[i]), py(s.y[i])}, stylePixels(style, 4), c, cv::FILLED,
                   cv::LINE_AA);
    }
    cv::rectangle(image, {x0, y0}, {x0 + panel_width, y0 + panel_height}, frame, 1);
    const cv::Size s = textSize(x_label, 0.45, style);
    drawText(image, x_label,
             {x0 + (panel_width - s.width) / 2, y0 + panel_height + stylePixels(style, 42)}, 0.45,
             style);
  }
  // Legend of the first panel's series.
  if (!panels.empty()) {
    int x = margin + left;
    const int y = height - legend_h / 2;
    for (const LineSeries& s : panels[0].series) {
      const cv::Scalar c = toScalar(s.color);
      cv::line(image, {x, y - 4}, {x + stylePixels(style, 26), y - 4}, c, stylePixels(style, 3),
               cv::LINE_AA);
      x += stylePixels(style, 32);
      drawText(image, s.name, {x, y}, 0.5, style);
      x += textSize(s.name, 0.5, style).width + stylePixels(style, 28);
    }
  }
  return image;
}

}  // namespace render
