// A glTF 2.0 binary (.glb) assembled in memory: meshes of float vertex attributes and uint32
// indices, PBR materials, a node tree and scale animations, all in one buffer.
//
// Conventions (glTF 2.0 specification):
// - Accessors: POSITION and NORMAL are float VEC3, COLOR_0 is float VEC4, indices are uint32
//   SCALAR; every POSITION accessor carries its min and max, as the specification requires.
// - A node's matrix is column-major, local to its parent. A node that an animation targets has no
//   matrix (only translation, rotation and scale may be animated).
// - Animation times are seconds; outputs are scale VEC3.
// - The container: the 12-byte header ("glTF", version 2, total length), then the JSON chunk
//   padded with spaces and the BIN chunk padded with zeros, each to a multiple of 4 bytes.
// Each accessor gets its own buffer view, aligned to 4 bytes. The output's bytes depend only on
// what was added and in what order.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace viz {

struct GlbPrimitive {
  bool lines = false;  // LINES (2 indices each), else TRIANGLES (3)
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // empty, or one per position
  std::vector<Eigen::Vector4f> colors;   // empty, or one per position (COLOR_0)
  std::vector<std::uint32_t> indices;
  int material = -1;
};

class GlbBuilder {
 public:
  GlbBuilder();

  // alpha_blend: alphaMode BLEND, else OPAQUE.
  int addMaterial(const std::string& name, const std::array<float, 4>& rgba, float metallic,
                  float roughness, bool alpha_blend);
  int addMesh(const std::string& name, const std::vector<GlbPrimitive>& primitives);
  // A node under `parent` (-1: a root of the scene), with an optional mesh and local matrix.
  int addNode(const std::string& name, int parent, std::optional<int> mesh = std::nullopt,
              std::optional<Eigen::Matrix4f> matrix = std::nullopt);
  // One animation channel per node: its uniform scale at the given times, linearly interpolated.
  struct ScaleTrack {
    int node = 0;
    std::vector<float> times, scales;
  };
  void addScaleAnimation(const std::string& name, const std::vector<ScaleTrack>& tracks);

  std::string bytes() const;

 private:
  int addAccessor(const void* data, size_t bytes, int component_type, size_t count,
                  const char* type, std::optional<int> target, nlohmann::json extra = {});

  nlohmann::json json_;
  std::string bin_;
};

}  // namespace viz
