// Histogram figures: small multiples, one panel per series, stacked vertically over one shared x
// axis, so distributions of the same quantity compare at a glance. Drawn with OpenCV (Hershey
// fonts: ASCII text only) on a white BGR image; no GL needed.
//
// Conventions: bins are equal on the axis (in log10 of the value for a log axis) between lo and
// hi; values below lo (including zero and negatives on a log axis) fall into the first bin and
// values above hi into the last, whose tick labels say so ("<=lo", ">=hi"). Bar heights are the
// share of the panel's values, on one y scale for all panels.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/overlay.h"

namespace render {

struct HistogramSeries {
  std::string title;  // panel title, e.g. "optimize (n = 74)"
  Eigen::Vector3f color;
  std::vector<double> values;
};

struct HistogramAxis {
  double lo = 1e-4, hi = 1;
  bool log = true;
  int bins = 30;
  double tick_scale = 1;  // tick labels show value * tick_scale (e.g. 1000 for mm)
  std::string label;      // below the axis
  struct Marker {
    double value;
    std::string label;
  };
  std::vector<Marker> markers;  // dashed vertical lines in every panel
};

// The bin a value falls in (see the header comment).
int histogramBin(const HistogramAxis& axis, double value);
// Counts per bin.
std::vector<int> histogramCounts(const HistogramAxis& axis, const std::vector<double>& values);

// The whole figure: title at the top, then one panel per series, then the axis.
cv::Mat drawHistograms(const std::string& title, const std::vector<HistogramSeries>& series,
                       const HistogramAxis& axis, int width = 1000, int panel_height = 170,
                       const OverlayStyle& style = {});

}  // namespace render
