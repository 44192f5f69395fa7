#include "viz/arrow_scale_legend.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace viz {
namespace {

double roundLengthBelow(double metres) {
  const double decade = std::pow(10.0, std::floor(std::log10(metres)));
  for (const double m : {5.0, 2.0, 1.0}) {
    if (m * decade <= metres) return m * decade;
  }
  return decade;
}

enum class Meaning { kCostGradient, kRigidCostGradient, kIkError };

Meaning meaningOf(const Arrow& a) {
  if (a.group == ArrowGroup::kRobot) return Meaning::kIkError;
  return a.kind == kRigidArrows ? Meaning::kRigidCostGradient : Meaning::kCostGradient;
}

}  // namespace

std::string lengthText(double metres) {
  char text[32];
  if (metres >= 1) {
    std::snprintf(text, sizeof(text), "%g m", metres);
  } else if (metres >= 0.01) {
    std::snprintf(text, sizeof(text), "%g cm", std::round(metres * 1e4) / 100);
  } else {
    std::snprintf(text, sizeof(text), "%g mm", std::round(metres * 1e5) / 100);
  }
  return text;
}

std::vector<render::ScaleBar> arrowScaleBars(const std::vector<Arrow>& arrows,
                                             const ArrowScales& scales,
                                             const render::Camera& camera, double arrow_length) {
  std::vector<double> depths;
  for (const Arrow& a : arrows) {
    const double z = (camera.X_CW() * a.origin).z();
    if (z > camera.near()) depths.push_back(z);
  }
  if (depths.empty() || !(arrow_length > 0)) return {};
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  const double depth = depths[depths.size() / 2];
  const double length = std::max(1e-3, roundLengthBelow(arrow_length / 2));
  const int pixels = static_cast<int>(std::lround(length * camera.pixelsPerMetre(depth)));

  std::vector<render::ScaleBar> bars;
  for (const Meaning meaning :
       {Meaning::kCostGradient, Meaning::kRigidCostGradient, Meaning::kIkError}) {
    const auto drawn = std::find_if(arrows.begin(), arrows.end(), [&](const Arrow& a) {
      return meaningOf(a) == meaning && a.vector.squaredNorm() > 0;
    });
    if (drawn == arrows.end()) continue;
    const double value = length / scales[drawn->kind];
    const std::string stands_for =
        meaning == Meaning::kIkError             ? render::formatNumber(value) + " m IK error"
        : meaning == Meaning::kRigidCostGradient ? render::formatNumber(value) + " cost/m (rigid)"
                                                 : render::formatNumber(value) + " cost/m";
    bars.push_back({pixels, lengthText(length) + " = " + stands_for});
  }
  return bars;
}

}  // namespace viz
