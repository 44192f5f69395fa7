#include "viz/evaluation_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "render/camera.h"
#include "render/histogram.h"
#include "render/layers.h"
#include "render/overlay.h"
#include "render/renderer.h"
#include "viz/environment_layers.h"
#include "viz/offscreen_session.h"

namespace viz {
namespace {

using augment::ScoredExample;

std::vector<const ScoredExample*> usedOf(const std::string& method,
                                         const std::vector<ScoredExample>& examples) {
  std::vector<const ScoredExample*> out;
  for (const ScoredExample& e : examples)
    if (e.method == method && e.used) out.push_back(&e);
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

Eigen::Vector3f methodColor(const std::string& method) {
  if (method == "none") return {0.25f, 0.25f, 0.25f};
  if (method == "gaussian") return {0.85f, 0.45f, 0.1f};
  if (method == "paper") return {0.15f, 0.35f, 0.8f};
  if (method == "paper+learned") return {0.2f, 0.6f, 0.3f};
  if (method == "contact") return {0.75f, 0.15f, 0.55f};
  return {0.45f, 0.2f, 0.7f};  // contact+learned
}

cv::Mat resimHistogramFigure(const std::vector<std::string>& methods,
                             const std::vector<ScoredExample>& examples) {
  render::HistogramAxis axis;
  axis.lo = 1e-4;  // 0.1 mm: below it (the simulator's floor) everything lands in the first bin
  axis.hi = 1.0;
  axis.log = true;
  axis.bins = 32;
  axis.tick_scale = 1000;
  axis.label = "mean re-simulation error per example (mm, log scale)";
  axis.markers.push_back({augment::kImpossibleError, "5 cm"});
  std::vector<render::HistogramSeries> series;
  for (const std::string& m : methods) {
    render::HistogramSeries s;
    s.color = methodColor(m);
    for (const ScoredExample* e : usedOf(m, examples)) s.values.push_back(e->resim.mean);
    char title[160];
    std::snprintf(title, sizeof title, "%s: %zu examples, median %.3g mm", m.c_str(),
                  s.values.size(), 1000 * median(s.values));
    s.title = title;
    series.push_back(std::move(s));
  }
  return render::drawHistograms("Re-simulation error by method", series, axis);
}

cv::Mat topDownMapFigure(const augment::Scene& scene, const std::vector<std::string>& methods,
                         const std::vector<ScoredExample>& examples, int panel_width) {
  // A distant, narrow camera straight down: nearly orthographic, world x to the right, y up.
  const augment::Aabb& ws = scene.workspace;
  const Eigen::Vector3d centre = 0.5 * (ws.min + ws.max);
  const double span_x = (ws.max.x() - ws.min.x()) * 1.1, span_y = (ws.max.y() - ws.min.y()) * 1.1;
  const int panel_height = static_cast<int>(std::lround(panel_width * span_y / span_x));
  const double height = 8.0;
  const double fov = 2 * std::atan(0.5 * span_y / height) * 180 / M_PI;
  const render::Camera camera =
      render::Camera::lookAt({centre.x(), centre.y(), height}, {centre.x(), centre.y(), 0},
                             {0, 1, 0}, fov, panel_width, panel_height);

  OffscreenSession session(scene, ViewSettings{});
  render::Renderer& renderer = session.renderer();

  // Environment translucent, so ropes under the hood and beside the engine stay visible.
  std::vector<std::unique_ptr<render::Layer>> fixed;
  for (std::unique_ptr<render::MeshLayer>& layer : environmentLayers(scene)) {
    layer->alpha = 0.35f;
    fixed.push_back(std::move(layer));
  }
  fixed.push_back(std::make_unique<render::BoxWireframeLayer>("workspace", ws.min, ws.max,
                                                              Eigen::Vector3f(0.3f, 0.3f, 0.3f)));
  std::vector<render::Points> originals;
  for (const ScoredExample* e : usedOf("none", examples))
    for (const augment::Points& rope : e->ropes) originals.push_back(rope);
  const double radius = scene.rope.radius;
  fixed.push_back(std::make_unique<render::TubeLayer>(
      "originals", originals, 0.5 * radius,
      render::Colors(originals.size(), Eigen::Vector3f(0.05f, 0.05f, 0.05f))));

  const int columns = methods.size() > 2 ? 2 : static_cast<int>(methods.size());
  const int rows = (static_cast<int>(methods.size()) + columns - 1) / std::max(1, columns);
  cv::Mat figure(rows * panel_height, columns * panel_width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < methods.size(); ++i) {
    std::vector<render::Points> ropes;
    const std::vector<const ScoredExample*> used = usedOf(methods[i], examples);
    for (const ScoredExample* e : used)
      for (const augment::Points& rope : e->ropes) ropes.push_back(rope);
    render::TubeLayer tubes("ropes", ropes, 0.4 * radius,
                            render::Colors(ropes.size(), methodColor(methods[i])));
    std::vector<render::Layer*> layers;
    for (auto& l : fixed) layers.push_back(l.get());
    if (methods[i] != "none") layers.push_back(&tubes);
    const render::Frame frame = renderer.render(camera, layers);
    cv::Mat panel;
    cv::cvtColor(frame.color, panel, cv::COLOR_BGRA2BGR);
    char title[160];
    std::snprintf(title, sizeof title, "%s: %zu ropes", methods[i].c_str(), used.size());
    render::drawTitle(panel, title);
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    panel.copyTo(figure(cv::Rect(c * panel_width, r * panel_height, panel_width, panel_height)));
  }
  return figure;
}

}  // namespace viz
