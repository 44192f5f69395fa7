#include "augment/polyline.h"

#include <algorithm>

#include "core/input_error.h"

namespace augment {

double polylineLength(const Points& polyline) {
  double length = 0;
  for (size_t i = 1; i < polyline.size(); ++i) length += (polyline[i] - polyline[i - 1]).norm();
  return length;
}

Points resampleByArcLength(const Points& polyline, int n) {
  AUGSCOPE_CHECK(polyline.size() >= 2 && n >= 2, "polyline of %zu points to %d", polyline.size(),
                 n);
  std::vector<double> s(polyline.size(), 0.0);
  for (size_t i = 1; i < polyline.size(); ++i)
    s[i] = s[i - 1] + (polyline[i] - polyline[i - 1]).norm();
  Points out(n);
  out.front() = polyline.front();
  out.back() = polyline.back();
  size_t seg = 0;
  for (int i = 1; i + 1 < n; ++i) {
    const double target = s.back() * i / (n - 1);
    while (seg + 2 < polyline.size() && s[seg + 1] < target) ++seg;
    const double len = s[seg + 1] - s[seg];
    const double t = len > 0 ? std::clamp((target - s[seg]) / len, 0.0, 1.0) : 0.0;
    out[i] = (1 - t) * polyline[seg] + t * polyline[seg + 1];
  }
  return out;
}

}  // namespace augment
