#include "viz/fit_figure.h"

#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "augment/polyline.h"
#include "render/camera.h"
#include "render/image_io.h"
#include "render/layers.h"
#include "render/renderer.h"
#include "viz/environment_layers.h"
#include "viz/frame_scene.h"
#include "viz/offscreen_session.h"

namespace viz {
namespace {

const Eigen::Vector3f kKeptColor{0.55f, 0.55f, 0.58f};
const Eigen::Vector3f kRopeColor{0.1f, 0.25f, 0.85f};
const Eigen::Vector3f kFitPointColor{0.02f, 0.02f, 0.1f};

void title(cv::Mat& image, const std::string& text) {
  cv::putText(image, text, cv::Point(16, 34), cv::FONT_HERSHEY_SIMPLEX, 0.8,
              cv::Scalar(20, 20, 20, 255), 2, cv::LINE_AA);
}

}  // namespace

void writeFitFigure(const augment::Scene& scene, const augment::Points& raw_cloud,
                    const augment::StateFit& fit, const std::filesystem::path& png) {
  const augment::Points& rope = fit.fit.rope;
  Eigen::Vector3d lo = rope[0], hi = rope[0];
  for (const Eigen::Vector3d& p : rope) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d target = (lo + hi) / 2;
  const double fov = 40;
  const double distance =
      std::max(0.4, 0.5 * (hi - lo).norm() / std::tan(fov / 2 * M_PI / 180.0) + 0.1);
  double azimuth = -M_PI / 2, elevation = 0.5;
  if (!scene.cameras.empty()) {
    const Eigen::Vector3d orbit = render::Camera::orbitParameters(
        scene.cameras[0].eye, scene.cameras[0].target, Eigen::Vector3d::UnitZ());
    azimuth = orbit.x();
    elevation = orbit.y();
  }
  const render::Camera camera = render::Camera::orbit(target, azimuth, elevation, distance,
                                                      Eigen::Vector3d::UnitZ(), fov, 800, 600);

  std::vector<std::unique_ptr<render::Layer>> environment;
  for (std::unique_ptr<render::MeshLayer>& layer : environmentLayers(scene)) {
    layer->alpha = 0.45f;
    environment.push_back(std::move(layer));
  }
  render::PointsLayer cloud("cloud", raw_cloud, 0.0025, {kCloudColor});
  render::PointsLayer kept("kept", fit.filtered.points, 0.0012, {kKeptColor});
  // The fitted curve every 5 mm, coloured by whether its arc length is in an occluded span.
  const int samples = std::max(2, static_cast<int>(fit.fit.diagnostics.curve_length / 0.005) + 1);
  const augment::Points dense = augment::resampleByArcLength(rope, samples);
  std::vector<render::Colors> colors(1);
  double s = 0;
  for (int i = 0; i < samples; ++i) {
    if (i > 0) s += (dense[i] - dense[i - 1]).norm();
    bool occluded = false;
    for (const augment::OccludedSpan& span : fit.fit.diagnostics.occluded)
      occluded = occluded || (s >= span.begin && s <= span.end);
    colors[0].push_back(occluded ? kOccludedColor : kRopeColor);
  }
  render::TubeLayer tube("fit", {dense}, 0.8 * scene.rope.radius, {kRopeColor});
  tube.setPointColors(colors);
  render::PointsLayer points("fit points", rope, 1.15 * scene.rope.radius, {kFitPointColor});

  OffscreenSession session(scene, ViewSettings{});
  render::Renderer& renderer = session.renderer();
  std::vector<render::Layer*> left, right;
  for (const auto& layer : environment) {
    left.push_back(layer.get());
    right.push_back(layer.get());
  }
  left.push_back(&cloud);
  right.insert(right.end(), {&kept, &tube, &points});
  // Opaque layers first in the renderer's order; the translucent environment is drawn after them.
  cv::Mat a = renderer.render(camera, left).color.clone();
  cv::Mat b = renderer.render(camera, right).color.clone();
  const augment::RopeFitDiagnostics& d = fit.fit.diagnostics;
  title(a, "raw cloud: " + std::to_string(fit.filtered.raw) + " points");
  char text[160];
  std::snprintf(text, sizeof(text), "fit: %zu points, coverage %.0f%%, occluded in orange",
                rope.size(), 100 * d.coverage);
  title(b, text);
  cv::Mat figure;
  cv::hconcat(a, b, figure);
  render::writePng(png, figure, {{"Software", "augscope fit-rope"}});
}

}  // namespace viz
