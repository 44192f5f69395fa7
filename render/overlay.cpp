#include "render/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace render {
namespace {

// Fills r (clipped to the image) with the panel colour at the style's opacity.
void panel(cv::Mat& image, cv::Rect r, const OverlayStyle& s) {
  r &= cv::Rect(0, 0, image.cols, image.rows);
  if (r.empty()) return;
  cv::Mat roi = image(r);
  cv::Mat fill(roi.size(), roi.type(), s.panel);
  cv::addWeighted(fill, s.panel_opacity, roi, 1.0 - s.panel_opacity, 0.0, roi);
  if (image.channels() == 4) {
    // Panels are opaque in a transparent render.
    std::vector<cv::Mat> ch;
    cv::split(roi, ch);
    ch[3].setTo(255);
    cv::merge(ch, roi);
  }
}

}  // namespace

int stylePixels(const OverlayStyle& s, double v) {
  return std::max(1, static_cast<int>(std::lround(v * s.scale)));
}

void drawText(cv::Mat& image, const std::string& t, cv::Point at, double size,
              const OverlayStyle& s, int thickness) {
  cv::putText(image, t, at, s.font, size * s.scale, s.text, stylePixels(s, thickness), cv::LINE_AA);
}

cv::Size textSize(const std::string& t, double size, const OverlayStyle& s, int thickness,
                  int* baseline) {
  int base = 0;
  return cv::getTextSize(t, s.font, size * s.scale, stylePixels(s, thickness),
                         baseline ? baseline : &base);
}

cv::Scalar toScalar(const Eigen::Vector3f& rgb) {
  const auto c = [](float v) { return std::round(std::clamp(v, 0.0f, 1.0f) * 255.0); };
  return cv::Scalar(c(rgb.z()), c(rgb.y()), c(rgb.x()), 255);
}

std::string formatNumber(double v) {
  char buf[32];
  const double a = std::abs(v);
  if (v == 0) return "0";
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  if (a < 1e-3 || a >= 1e4) {
    std::snprintf(buf, sizeof(buf), "%.2e", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%.3g", v);
  }
  return buf;
}

cv::Rect drawTitle(cv::Mat& image, const std::string& title, const OverlayStyle& s) {
  int base = 0;
  const double size = 0.8;
  const cv::Size ts = textSize(title, size, s, 2, &base);
  const int m = stylePixels(s, 10);
  const cv::Rect box(m, m, ts.width + 2 * m, ts.height + base + 2 * m);
  panel(image, box, s);
  drawText(image, title, cv::Point(box.x + m, box.y + m + ts.height), size, s, 2);
  return box;
}

cv::Rect drawLabelledValues(cv::Mat& image, cv::Point top_left,
                            const std::vector<std::pair<std::string, std::string>>& rows,
                            const OverlayStyle& s) {
  const double size = 0.5;
  const int m = stylePixels(s, 8), gap = stylePixels(s, 14);
  int base = 0, label_w = 0, value_w = 0, row_h = 0;
  for (const auto& [label, value] : rows) {
    const cv::Size a = textSize(label, size, s, 1, &base), b = textSize(value, size, s, 1, &base);
    label_w = std::max(label_w, a.width);
    value_w = std::max(value_w, b.width);
    row_h = std::max({row_h, a.height, b.height});
  }
  const int line = row_h + base + stylePixels(s, 4);
  const cv::Rect box(top_left.x, top_left.y, label_w + gap + value_w + 2 * m,
                     line * static_cast<int>(rows.size()) + 2 * m);
  if (rows.empty()) return box;
  panel(image, box, s);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int y = box.y + m + static_cast<int>(i) * line + row_h;
    drawText(image, rows[i].first, cv::Point(box.x + m, y), size, s);
    const cv::Size vs = textSize(rows[i].second, size, s, 1, &base);
    drawText(image, rows[i].second, cv::Point(box.x + box.width - m - vs.width, y), size, s);
  }
  return box;
}

namespace {

// A panel of rows, each a key `key_width` wide (swatch, bar) then a label: the box at top_left, the
// row pitch, and where the first row's key and text sit.
struct KeyedRows {
  cv::Rect box;
  int line = 0, text_height = 0, margin = 0, label_x = 0;
  int rowTop(std::size_t i) const { return box.y + margin + static_cast<int>(i) * line; }
};

KeyedRows keyedRows(cv::Point top_left, const std::vector<std::string>& labels, int key_width,
                    double size, const OverlayStyle& s) {
  KeyedRows r;
  r.margin = stylePixels(s, 8);
  const int gap = stylePixels(s, 8);
  int base = 0, w = 0;
  for (const std::string& label : labels) {
    const cv::Size t = textSize(label, size, s, 1, &base);
    w = std::max(w, t.width);
    r.text_height = std::max(r.text_height, t.height);
  }
  r.line = std::max(r.text_height + base, stylePixels(s, 14)) + stylePixels(s, 5);
  r.box = cv::Rect(top_left.x, top_left.y, key_width + gap + w + 2 * r.margin,
                   r.line * static_cast<int>(labels.size()) + 2 * r.margin);
  r.label_x = r.box.x + r.margin + key_width + gap;
  return r;
}

}  // namespace

cv::Rect drawLegend(cv::Mat& image, cv::Point top_left, const std::vector<LegendEntry>& entries,
                    const OverlayStyle& s) {
  const double size = 0.5;
  const int sw = stylePixels(s, 22);
  std::vector<std::string> labels;
  for (const LegendEntry& e : entries) labels.push_back(e.label);
  const KeyedRows rows = keyedRows(top_left, labels, sw, size, s);
  if (entries.empty()) return rows.box;
  panel(image, rows.box, s);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int y0 = rows.rowTop(i);
    const cv::Rect swatch(rows.box.x + rows.margin, y0 + stylePixels(s, 2), sw,
                          rows.line - stylePixels(s, 7));
    cv::rectangle(image, swatch, toScalar(entries[i].color), cv::FILLED);
    cv::rectangle(image, swatch, s.text, 1);
    drawText(image, entries[i].label,
             cv::Point(rows.label_x, y0 + rows.text_height + stylePixels(s, 2)), size, s);
  }
  return rows.box;
}

cv::Rect drawScaleBars(cv::Mat& image, cv::Point top_left, const std::vector<ScaleBar>& bars,
                       const OverlayStyle& s) {
  const double size = 0.5;
  const int tick = stylePixels(s, 4), thickness = stylePixels(s, 2);
  int bar_w = 0;
  std::vector<std::string> labels;
  for (const ScaleBar& b : bars) {
    labels.push_back(b.label);
    bar_w = std::max(bar_w, std::max(2, b.pixels));
  }
  const KeyedRows rows = keyedRows(top_left, labels, bar_w, size, s);
  if (bars.empty()) return rows.box;
  panel(image, rows.box, s);
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const int y0 = rows.rowTop(i);
    const int mid = y0 + (rows.line - stylePixels(s, 5)) / 2;
    const int x0 = rows.box.x + rows.margin, x1 = x0 + std::max(2, bars[i].pixels) - 1;
    cv::line(image, {x0, mid}, {x1, mid}, s.text, thickness);
    cv::line(image, {x0, mid - tick}, {x0, mid + tick}, s.text, thickness);
    cv::line(image, {x1, mid - tick}, {x1, mid + tick}, s.text, thickness);
    drawText(image, bars[i].label,
             cv::Point(rows.label_x, y0 + rows.text_height + stylePixels(s, 2)), size, s);
  }
  return rows.box;
}

void drawColorbar(cv::Mat& image, cv::Rect bar, const Colormap& cmap, const std::string& label,
                  const OverlayStyle& s) {
  const double size = 0.45;
  const int m = stylePixels(s, 6);
  int base = 0;
  const std::string lo = formatNumber(cmap.min), hi = formatNumber(cmap.max);
  const int tick_w =
      std::max(textSize(lo, size, s, 1, &base).width, textSize(hi, size, s, 1, &base).width);
  const cv::Size ls = textSize(label, size, s, 1, &base);
  const cv::Rect box(bar.x - m, bar.y - ls.height - base - 2 * m, bar.width + tick_w + 4 * m,
                     bar.height + ls.height + base + 4 * m);
  panel(image, cv::Rect(box.x, box.y, std::max(box.width, ls.width + 2 * m), box.height), s);
  drawText(image, label, cv::Point(bar.x, bar.y - base - m), size, s);
  for (int row = 0; row < bar.height; ++row) {
    const double t = bar.height > 1 ? 1.0 - double(row) / (bar.height - 1) : 0.5;
    const double v = cmap.min + t * (cmap.max - cmap.min);
    const cv::Scalar c = toScalar(cmap(v));
    cv::line(image, cv::Point(bar.x, bar.y + row), cv::Point(bar.x + bar.width - 1, bar.y + row),
             c);
  }
  cv::rectangle(image, bar, s.text, 1);
  const auto tick = [&](double v, const std::string& t) {
    const double f = cmap.max > cmap.min ? (cmap.max - v) / (cmap.max - cmap.min) : 0.5;
    const int y = bar.y + static_cast<int>(std::lround(f * (bar.height - 1)));
    cv::line(image, cv::Point(bar.x + bar.width, y), cv::Point(bar.x + bar.width + m / 2, y),
             s.text);
    const cv::Size ts = textSize(t, size, s, 1, &base);
    drawText(image, t, cv::Point(bar.x + bar.width + m, y + ts.height / 2), size, s);
  };
  tick(cmap.max, hi);
  tick(cmap.min, lo);
  if (cmap.kind == ColormapKind::kDiverging && cmap.min < 0 && cmap.max > 0) tick(0.0, "0");
}

void drawInsetPlot(cv::Mat& image, cv::Rect box, const std::vector<PlotSeries>& series,
                   const PlotOptions& options, const OverlayStyle& s) {
  panel(image, box, s);
  const double size = 0.4;
  int base = 0;
  const int m = stylePixels(s, 6);
  const cv::Size th = textSize("0", size, s, 1, &base);
  int x_count = options.x_count;
  for (const PlotSeries& ps : series) x_count = std::max(x_count, static_cast<int>(ps.y.size()));
  // y range over the values that can be shown.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const auto shown = [&](double y) { return std::isfinite(y) && (!options.log_y || y > 0); };
  const auto ty = [&](double y) { return options.log_y ? std::log10(y) : y; };
  for (const PlotSeries& ps : series) {
    for (double y : ps.y) {
      if (shown(y)) {
        lo = std::min(lo, ty(y));
        hi = std::max(hi, ty(y));
      }
    }
  }
  if (!(lo <= hi)) lo = 0, hi = 1;
  // A cost that reaches exactly its optimum (1e-35) would squash everything else into a line.
  if (options.log_y && options.max_decades > 0) lo = std::max(lo, hi - options.max_decades);
  if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
  const std::string lo_text = formatNumber(options.log_y ? std::pow(10, lo) : lo);
  const std::string hi_text = formatNumber(options.log_y ? std::pow(10, hi) : hi);
  const int label_w = std::max(textSize(lo_text, size, s, 1, &base).width,
                               textSize(hi_text, size, s, 1, &base).width);
  const int title_h = options.title.empty() ? 0 : th.height + base + m;
  const cv::Rect plot(box.x + label_w + 2 * m, box.y + m + title_h, box.width - label_w - 3 * m,
                      box.height - title_h - 2 * m - th.height - base);
  if (plot.width < 4 || plot.height < 4) return;
  if (!options.title.empty()) {
    drawText(image, options.title, cv::Point(box.x + m, box.y + m + th.height), size, s);
  }
  cv::rectangle(image, plot, s.text, 1);
  drawText(image, hi_text, cv::Point(box.x + m, plot.y + th.height), size, s);
  drawText(image, lo_text, cv::Point(box.x + m, plot.y + plot.height), size, s);
  const std::string x_last = std::to_string(std::max(0, x_count - 1));
  drawText(image, "0", cv::Point(plot.x, plot.y + plot.height + th.height + m / 2), size, s);
  drawText(image, x_last,
           cv::Point(plot.x + plot.width - textSize(x_last, size, s, 1, &base).width,
                     plot.y + plot.height + th.height + m / 2),
           size, s);
  const auto toPixel = [&](double x, double y) {
    const double fx = x_count > 1 ? x / (x_count - 1) : 0.5;
    const double fy = std::clamp((ty(y) - lo) / (hi - lo), 0.0, 1.0);  // below the floor: on it
    return cv::Point(
        plot.x + static_cast<int>(std::lround(fx * (plot.width - 1))),
        plot.y + plot.height - 1 - static_cast<int>(std::lround(fy * (plot.height - 1))));
  };
  const int thick = stylePixels(s, 1.5);
  for (const PlotSeries& ps : series) {
    std::vector<cv::Point> run;  // consecutive drawable points
    const auto flush = [&] {
      if (run.size() >= 2) {
        cv::polylines(image, run, false, toScalar(ps.color), thick, cv::LINE_AA);
      } else if (run.size() == 1) {
        cv::circle(image, run[0], thick, toScalar(ps.color), cv::FILLED, cv::LINE_AA);
      }
      run.clear();
    };
    for (std::size_t i = 0; i < ps.y.size(); ++i) {
      if (shown(ps.y[i])) {
        run.push_back(toPixel(static_cast<double>(i), ps.y[i]));
      } else {
        flush();
      }
    }
    flush();
  }
  if (options.marker_x >= 0 && x_count > 0) {
    const int x = toPixel(std::min(options.marker_x, double(std::max(0, x_count - 1))),
                          options.log_y ? std::pow(10, lo) : lo)
                      .x;
    cv::line(image, cv::Point(x, plot.y), cv::Point(x, plot.y + plot.height - 1),
             cv::Scalar(40, 40, 200, 255), thick, cv::LINE_AA);
  }
}

}  // namespace render
