#include "viz/cloud_layers.h"

#include <algorithm>

#include "viz/frame_scene.h"

namespace viz {

std::unique_ptr<render::PointsLayer> cloudLayer(const augment::RecordedFit& fit,
                                                const augment::RigidTransform& X,
                                                const Eigen::Vector3d& c) {
  render::Points points;
  for (const augment::Points& cloud : fit.clouds) {
    for (const Eigen::Vector3d& p : cloud) points.push_back(X.apply(p, c));
  }
  const size_t count = points.size();
  auto layer = std::make_unique<render::PointsLayer>("cloud", std::move(points), 0.0012,
                                                     render::Colors(count, kCloudColor));
  // A few pixels across: 24 triangles per point draw the same dots as the default 120.
  layer->slices = 6;
  layer->stacks = 3;
  return layer;
}

render::Points polylineSpan(const render::Points& line, double a, double b) {
  render::Points out;
  double s = 0;
  for (size_t i = 1; i < line.size(); ++i) {
    const double length = (line[i] - line[i - 1]).norm();
    const double s0 = s, s1 = s + length;
    s = s1;
    if (s1 < a || s0 > b || length == 0) continue;
    const auto at = [&](double t) {
      return line[i - 1] + (t - s0) / length * (line[i] - line[i - 1]);
    };
    if (out.empty()) out.push_back(at(std::max(a, s0)));
    out.push_back(at(std::min(b, s1)));
  }
  if (out.size() < 2) out.clear();
  return out;
}

std::unique_ptr<render::TubeLayer> occludedLayer(const augment::RecordedFit& fit,
                                                 const std::vector<render::Points>& rope,
                                                 double radius) {
  std::vector<render::Points> spans;
  for (size_t s = 0; s < fit.occluded.size() && s < rope.size(); ++s) {
    for (const augment::OccludedSpan& span : fit.occluded[s]) {
      render::Points part = polylineSpan(rope[s], span.begin, span.end);
      if (!part.empty()) spans.push_back(std::move(part));
    }
  }
  if (spans.empty()) return nullptr;
  const size_t count = spans.size();
  // Thicker than the cloud's tube-surface points (at one radius, with the camera's noise).
  return std::make_unique<render::TubeLayer>("occluded", std::move(spans), 1.35 * radius,
                                             render::Colors(count, kOccludedColor));
}

}  // namespace viz
