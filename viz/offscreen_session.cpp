#include "viz/offscreen_session.h"

namespace viz {

OffscreenSession::OffscreenSession(const augment::Scene& scene, const ViewSettings& view)
    : context_(render::createOsmesaContext()) {
  render::RenderSettings settings;
  settings.background = scene.colors.background;
  settings.samples = view.samples;
  settings.fxaa = !view.no_fxaa;
  settings.transparent_background = view.transparent;
  renderer_ = std::make_unique<render::Renderer>(*context_, settings);
}

void OffscreenSession::useScene(const augment::Scene& scene) {
  renderer_->settings().background = scene.colors.background;
}

}  // namespace viz
