#include "viz/gltf_export.h"

#include <array>
#include <cstring>
#include <map>
#include <string>

#include "augment/json_reader.h"
#include "viz/glb_builder.h"

namespace viz {
namespace {

namespace fs = std::filesystem;

// The glTF being built: materials shared by colour, and the counts export-gltf reports.
struct SceneParts {
  GlbBuilder glb;
  std::map<std::array<float, 4>, int> material_of;
  int primitives = 0, triangles = 0;

  int material(const std::array<float, 4>& rgba) {
    const auto it = material_of.find(rgba);
    if (it != material_of.end()) return it->second;
    const int index = glb.addMaterial("material_" + std::to_string(material_of.size()), rgba, 0.0f,
                                      0.8f, rgba[3] < 1.0f);
    return material_of[rgba] = index;
  }

  // A primitive of the given corners (3 or 2 indices each) over the vertices it uses. Vertices
  // with the same bits in every attribute written are joined (a tube's seam repeats them).
  GlbPrimitive primitive(const std::vector<render::Vertex>& vertices,
                         const std::vector<std::uint32_t>& corners_of, int corners, bool normals,
                         bool colors, int material_index) {
    using Bits = std::array<std::uint32_t, 10>;
    std::map<Bits, std::uint32_t> local;
    GlbPrimitive p;
    p.lines = corners == 2;
    p.material = material_index;
    for (const std::uint32_t v : corners_of) {
      const render::Vertex& x = vertices[v];
      Bits key{};
      std::memcpy(key.data(), x.position, 3 * sizeof(float));
      if (normals) std::memcpy(key.data() + 3, x.normal, 3 * sizeof(float));
      if (colors) std::memcpy(key.data() + 6, x.color, 4 * sizeof(float));
      const auto [it, added] = local.emplace(key, std::uint32_t(p.positions.size()));
      if (added) {
        p.positions.emplace_back(x.position[0], x.position[1], x.position[2]);
        if (normals) p.normals.emplace_back(x.normal[0], x.normal[1], x.normal[2]);
        if (colors) p.colors.emplace_back(x.color[0], x.color[1], x.color[2], x.color[3]);
      }
      p.indices.push_back(it->second);
    }
    ++primitives;
    if (corners == 3) triangles += int(corners_of.size() / 3);
    return p;
  }
};

// The meshes of one layer's batches: triangles grouped by colour (one material each, alpha the
// layer's), vertex colours kept only for triangles whose corners differ; lines likewise.
std::vector<GlbPrimitive> layerPrimitives(SceneParts& parts,
                                          const std::vector<render::Batch>& batches, float alpha) {
  std::vector<GlbPrimitive> out;
  for (const render::Batch& b : batches) {
    if (!b.texture_rgba.empty()) continue;  // the SDF slice: a texture, not exported
    const int corners = b.primitive == render::Primitive::kTriangles ? 3 : 2;
    std::map<std::array<float, 4>, std::vector<std::uint32_t>> by_colour;
    std::vector<std::uint32_t> varying;
    for (size_t i = 0; i + size_t(corners) <= b.indices.size(); i += size_t(corners)) {
      const float* c0 = b.vertices[b.indices[i]].color;
      bool same = true;
      for (int k = 1; k < corners; ++k)
        same = same && std::memcmp(c0, b.vertices[b.indices[i + k]].color, 4 * sizeof(float)) == 0;
      auto& target = same ? by_colour[{c0[0], c0[1], c0[2], c0[3] * alpha}] : varying;
      target.insert(target.end(), b.indices.begin() + long(i),
                    b.indices.begin() + long(i) + corners);
    }
    const bool normals = corners == 3 && b.lit;
    for (const auto& [rgba, primitives] : by_colour)
      out.push_back(
          parts.primitive(b.vertices, primitives, corners, normals, false, parts.material(rgba)));
    if (!varying.empty())
      out.push_back(parts.primitive(b.vertices, varying, corners, normals, true,
                                    parts.material({1, 1, 1, alpha})));
  }
  return out;
}

// What makes a layer the same from one step to the next: its batches, pose and alpha.
std::uint64_t layerHash(const render::Layer& layer, const std::vector<render::Batch>& batches) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  };
  for (const render::Batch& b : batches) {
    mix(b.vertices.data(), b.vertices.size() * sizeof(render::Vertex));
    mix(b.indices.data(), b.indices.size() * sizeof(std::uint32_t));
  }
  mix(layer.X_WL.matrix().data(), 16 * sizeof(double));
  mix(&layer.alpha, sizeof layer.alpha);
  return h;
}

// One layer node over a span of steps [first, end).
struct SpanNode {
  int node = 0;
  std::uint64_t hash = 0;
  int first = 0, end = 0;
};

// Scale 1 during [first, end) and 0 outside, as LINEAR keys (times in seconds) that switch within
// a millisecond: the track that shows a span's node only during its steps.
GlbBuilder::ScaleTrack visibility(int node, int first, int end, int steps,
                                  double seconds_per_step) {
  constexpr double kSwitch = 1e-3;
  std::vector<std::pair<double, float>> keys;
  const double a = first * seconds_per_step, b = end * seconds_per_step,
               total = steps * seconds_per_step;
  if (first > 0)
    keys.insert(keys.end(), {{0.0, 0.0f}, {a - kSwitch, 0.0f}, {a, 1.0f}});
  else
    keys.push_back({0.0, 1.0f});
  if (end < steps)
    keys.insert(keys.end(), {{b - kSwitch, 1.0f}, {b, 0.0f}, {total, 0.0f}});
  else
    keys.push_back({total, 1.0f});
  GlbBuilder::ScaleTrack track;
  track.node = node;
  for (const auto& [time, scale] : keys) {
    track.times.push_back(float(time));
    track.scales.push_back(scale);
  }
  return track;
}

}  // namespace

GltfSummary exportGltf(const pipeline::RunData& data, const augment::AugmentationResult& aug,
                       const std::vector<int>& steps, const ViewOptions& view,
                       double seconds_per_step, const fs::path& out) {
  const augment::Scene& scene = data.resources->scene;
  SceneParts parts;
  GltfSummary summary;
  // z-up to y-up: (x, y, z) -> (x, z, -y).
  Eigen::Matrix4f y_up;
  y_up << 1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1;
  const int root = parts.glb.addNode("augscope", -1, std::nullopt, y_up);

  // The environment, from the scene's meshes.
  const int environment = parts.glb.addNode("environment", root);
  for (const augment::EnvironmentMesh& m : scene.environment) {
    std::vector<render::Vertex> vertices(m.mesh.vertices.size());
    for (size_t i = 0; i < vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) vertices[i].position[k] = float(m.mesh.vertices[i][k]);
    std::vector<std::uint32_t> triangles;
    for (const Eigen::Vector3i& t : m.mesh.triangles)
      for (int k = 0; k < 3; ++k) triangles.push_back(std::uint32_t(t[k]));
    const int material = parts.material({m.color.x(), m.color.y(), m.color.z(), 1.0f});
    const int mesh = parts.glb.addMesh(
        m.name, {parts.primitive(vertices, triangles, 3, false, false, material)});
    parts.glb.addNode("environment/" + m.name, environment, mesh);
  }

  // The layers of every step, one node per unchanged span.
  FrameScene frame(data);
  ViewOptions shared = withArrowScales(view, sharedArrowScales(frame, aug, steps, {view}));
  std::map<std::string, SpanNode> open;  // by layer key: its name, "#k" for the k-th repeat
  std::vector<SpanNode> spans;
  for (int s = 0; s < int(steps.size()); ++s) {
    frame.show({&aug, steps[size_t(s)], std::nullopt}, shared);
    const std::vector<render::Layer*> layers = frame.layers();
    std::map<std::string, int> repeats;  // a link with several visuals has several layers
    // The environment's layers come first; they are exported from the scene above.
    for (size_t i = scene.environment.size(); i < layers.size(); ++i) {
      const render::Layer* layer = layers[i];
      if (!layer->enabled || layer->alpha <= 0) continue;
      const int repeat = repeats[layer->name()]++;
      const std::string key = layer->name() + (repeat ? "#" + std::to_string(repeat) : "");
      const std::vector<render::Batch> batches = layer->build();
      const std::uint64_t hash = layerHash(*layer, batches);
      auto it = open.find(key);
      if (it != open.end() && it->second.hash == hash && it->second.end == s) {
        it->second.end = s + 1;
        continue;
      }
      if (it != open.end()) spans.push_back(it->second);
      const std::string name =
          steps.size() > 1 ? key + "@" + std::to_string(steps[size_t(s)]) : key;
      const int shown = parts.glb.addNode(name, root);  // no matrix: the animation sets its scale
      const std::vector<GlbPrimitive> primitives = layerPrimitives(parts, batches, layer->alpha);
      std::optional<int> mesh;
      if (!primitives.empty()) mesh = parts.glb.addMesh(layer->name(), primitives);
      parts.glb.addNode(name + "/pose", shown, mesh, layer->X_WL.matrix().cast<float>());
      open[key] = {shown, hash, s, s + 1};
    }
    // Layers absent at this step close their span.
    for (auto it = open.begin(); it != open.end();) {
      if (it->second.end <= s) {
        spans.push_back(it->second);
        it = open.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (const auto& [name, span] : open) spans.push_back(span);

  std::vector<GlbBuilder::ScaleTrack> tracks;
  for (const SpanNode& span : spans)
    if (span.first > 0 || span.end < int(steps.size()))
      tracks.push_back(
          visibility(span.node, span.first, span.end, int(steps.size()), seconds_per_step));
  if (!tracks.empty()) parts.glb.addScaleAnimation("steps", tracks);

  summary.nodes = int(spans.size() + scene.environment.size());
  summary.meshes = parts.primitives;
  summary.materials = int(parts.material_of.size());
  summary.triangles = parts.triangles;
  summary.animated_nodes = int(tracks.size());
  augment::writeFileAtomically(out, parts.glb.bytes());
  return summary;
}

}  // namespace viz
