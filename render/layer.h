// Layer: one drawable thing in a render, shaped like a Polyscope quantity. It has a name, an
// enabled flag and draw(camera, target); it builds its GPU buffers from its CPU geometry (build())
// on first use and drops them on refresh(). Layers take plain arrays (points, vectors, colours) and
// never see an objective; the adapter from the method's data to layers lives in viz/.
//
// A layer with alpha < 1 is a translucent ghost: the renderer draws it after all opaque layers,
// front surface only (depth pre-pass), and leaves it out of the depth and mask outputs. id is the
// value the layer writes into the object-id mask (0 means background).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/camera.h"

namespace render {

// One vertex as uploaded: position and normal in the layer frame, linear RGBA colour in [0, 1],
// texture coordinate.
struct Vertex {
  float position[3];
  float normal[3];
  float color[4];
  float uv[2];
};

enum class Primitive { kTriangles, kLines };

// A piece of CPU geometry drawn with one set of state.
struct Batch {
  Primitive primitive = Primitive::kTriangles;
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  bool lit = true;  // false: the colour is used as is (lines, heatmaps, flat test colours)
  float line_width_px = 1.0f;  // kLines: screen-space width in pixels (real quads, not glLineWidth)
  bool polygon_offset = false;  // push the fill back so lines drawn on it win the depth test
  // RGBA8 texture multiplied into the colour (empty: none), row 0 at uv.y = 0, linear filtering.
  std::vector<std::uint8_t> texture_rgba;
  int texture_width = 0, texture_height = 0;

  int triangleCount() const {
    return primitive == Primitive::kTriangles ? static_cast<int>(indices.size() / 3) : 0;
  }
};

// Fixed lighting in the camera frame (OpenCV axes): ambient + a directional headlight along the
// view direction + a directional key light from the upper left, Lambertian, two-sided (normals are
// flipped to face the viewer). intensity = min(1, ambient + headlight max(0, -n.z) +
// key max(0, n . key_direction_C)); lit colour = rgb * intensity.
struct Lighting {
  float ambient = 0.35f;
  float headlight = 0.45f;
  float key = 0.35f;
  Eigen::Vector3f key_direction_C = Eigen::Vector3f(-0.45f, -0.75f, -0.48f).normalized();
  // The same formula as the shader, for tests and legends. normal_C must face the viewer.
  Eigen::Vector3f shade(const Eigen::Vector3f& rgb, const Eigen::Vector3f& normal_C) const;
};

enum class Pass { kColor, kIds };
struct GlPrograms;  // defined inside render/ (renderer.cpp)

// What a layer draws into: the pass, the viewport and the renderer's shader programs.
struct DrawTarget {
  Pass pass = Pass::kColor;
  int width = 0, height = 0;
  Lighting lighting;
  const GlPrograms* programs = nullptr;
};

class Layer {
 public:
  explicit Layer(std::string name);
  virtual ~Layer();
  Layer(const Layer&) = delete;
  Layer& operator=(const Layer&) = delete;

  const std::string& name() const { return name_; }
  bool enabled = true;
  float alpha = 1.0f;
  std::uint16_t id = 0;
  // A layer whose geometry, pose and colour stay the same from frame to frame (the environment):
  // the renderer may draw the opaque cacheable layers once into a cached background and start later
  // frames from a copy of it, while the camera, the set of such layers, their poses, alpha and
  // generation() are unchanged.
  bool cacheable = false;
  // Annotations that must never hide (arrows inside a mesh): drawn last over everything, depth
  // tested only against each other, and left out of the depth and mask outputs.
  bool on_top = false;
  // X-ray (> 0, opaque layers only): where something else hides this layer, it shows through at
  // this alpha (a second colour pass with the depth test reversed, after the translucent layers;
  // not in the depth and mask outputs). Back faces are culled in that pass (triangles wound
  // counter-clockwise seen from outside), so a layer does not show through itself.
  float xray_alpha = 0.0f;
  // Translucent layers get a depth pre-pass so that only their front surface blends; a layer that
  // cannot overlap itself on screen (a plane) turns it off to save a pass.
  bool depth_prepass = true;
  // Pose of the layer frame in the world: vertices are given in the layer frame (identity: world).
  // Changing it needs no refresh().
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();

  // Draws the layer (builds GPU buffers first if needed). The renderer sets the GL state.
  void draw(const Camera& camera, const DrawTarget& target);
  // Builds the GPU buffers if needed (needs the context current); draw() calls it itself.
  void upload();
  // Centre of the layer's bounding box in the world frame (valid after upload(); the renderer
  // sorts opaque layers front to back by it, which saves shading hidden fragments).
  Eigen::Vector3d centre_W() const { return X_WL * centre_L_; }
  // The bounding box of the vertices in the layer frame, and the widest screen-space line (px),
  // valid after upload(): with them the renderer bounds where the layer can draw on screen.
  const Eigen::AlignedBox3d& box_L() const { return box_L_; }
  float lineWidthPx() const { return line_width_px_; }
  // Only lines (a wireframe): the renderer draws these after the opaque surfaces, so that a line
  // lying on a surface wins the depth tie whatever the layers' order.
  bool linesOnly() const { return lines_only_; }
  // Drops the GPU buffers; the next draw rebuilds them from the current CPU data.
  void refresh();
  // Unique per layer and per refresh(): changes whenever the CPU geometry may have changed.
  unsigned generation() const { return generation_; }
  // The CPU geometry of this layer (what draw uploads). Public so tests can count triangles.
  virtual std::vector<Batch> build() const = 0;
  int triangleCount() const;

 private:
  struct Gpu;
  std::string name_;
  std::vector<std::unique_ptr<Gpu>> gpu_;
  unsigned serial_ = 0;  // context the buffers belong to
  unsigned generation_ = 0;
  bool built_ = false;
  Eigen::Vector3d centre_L_ = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d box_L_;
  float line_width_px_ = 0;
  bool lines_only_ = false;
};

}  // namespace render
