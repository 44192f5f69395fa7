// The one set-up of offscreen drawing that every command and the Python module use: an OSMesa
// context and a renderer on it, with the scene's background colour and the view's multisampling
// and transparency.
#pragma once

#include <memory>

#include "augment/scene.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "viz/view_settings.h"

namespace viz {

class OffscreenSession {
 public:
  OffscreenSession(const augment::Scene& scene, const ViewSettings& view);

  render::Renderer& renderer() { return *renderer_; }
  // Draw another run's scene next: its background (a gallery may hold runs of several scenes).
  void useScene(const augment::Scene& scene);

 private:
  std::unique_ptr<render::GlContext> context_;  // first: outlives the renderer that draws in it
  std::unique_ptr<render::Renderer> renderer_;
};

}  // namespace viz
