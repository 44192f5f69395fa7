// Line charts with intervals: small multiples side by side, one panel per metric over one shared x
// axis, each series a line with dots at its points over a translucent band from lo to hi (e.g. a
// mean and its 95% interval). Drawn with OpenCV (Hershey fonts: ASCII text only) on a white BGR
// image; no GL needed.
//
// Conventions: x is on a log2 axis with a tick at every x of the first series (training-set sizes
// double); y is linear between y_lo and y_hi (when y_lo ≥ y_hi: the data's range, bands included,
// padded by 5% and rounded out to 0.05,
// then kept within [y_floor, y_ceiling], e.g. [0, 1] for a share). Points outside the y range are
// clipped to the frame.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/overlay.h"

namespace render {

struct LineSeries {
  std::string name;
  Eigen::Vector3f color;             // RGB in [0, 1]
  std::vector<double> x, y, lo, hi;  // lo and hi may be empty (no band)
};

struct LinePanel {
  std::string title;
  std::vector<LineSeries> series;
  double y_lo = 0, y_hi = 0;
  double y_floor = -1e300, y_ceiling = 1e300;  // the automatic range stays within these
};

// The whole figure: title at the top, the panels in a row, the x label and a legend of the first
// panel's series below them.
cv::Mat drawLineCharts(const std::string& title, const std::vector<LinePanel>& panels,
                       const std::string& x_label, int panel_width = 480, int panel_height = 360,
                       const OverlayStyle& style = {});

}  // namespace render
