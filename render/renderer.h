// Renderer: turns a camera and a list of layers into a Frame. Colour is drawn into a framebuffer
// object (single-sample and smoothed by FXAA after readback, or multisampled and resolved with a
// blit); depth and the object-id mask come from a second, single-sample pass (only when asked for)
// that writes each fragment's camera-frame z (metres, exact: no depth-buffer linearization) and its
// layer id, so both are free of multisampling blends.
// All images are top-down (row 0 is the top of the view), as OpenCV expects.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "render/camera.h"
#include "render/gl_context.h"
#include "render/layer.h"

namespace render {

struct RenderSettings {
  Eigen::Vector3f background{1, 1, 1};
  bool transparent_background = false;  // colour alpha 0 where nothing was drawn (straight alpha)
  // Antialiasing. 1 sample with `fxaa` is the fast default (a post-process, render/fxaa.h);
  // 4 is multisampling for print figures. llvmpipe costs as much at 2 as at 4.
  int samples = 1;   // clamped to GL_MAX_SAMPLES
  bool fxaa = true;  // only at 1 sample
  Lighting lighting;
};

enum FramePart : unsigned { kColor = 1u, kDepth = 2u, kMask = 4u };

struct Frame {
  cv::Mat color;  // CV_8UC4 BGRA
  cv::Mat depth;  // CV_32F, camera-frame z in metres; 0 where nothing was drawn
  cv::Mat mask;   // CV_16U layer ids; 0 where nothing was drawn
};

class Renderer {
 public:
  // The context must stay alive and current while the renderer is used.
  explicit Renderer(GlContext& context, RenderSettings settings = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  RenderSettings& settings() { return settings_; }
  int samples() const;  // the multisample count in use

  // Framebuffers follow the camera's size. Disabled layers are skipped; opaque layers are drawn
  // front to back (sorted by the camera depth of their box centres), then translucent ones
  // (alpha < 1) in the given order.
  Frame render(const Camera& camera, const std::vector<Layer*>& layers, unsigned parts = kColor);
  // Clear and read back only: the floor cost of a frame at this size (benchmark).
  Frame clearOnly(const Camera& camera);

 private:
  struct Impl;
  GlContext& context_;
  RenderSettings settings_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
