#include "viz/gltf_export.h"

#include <assimp/GltfMaterial.h>
#include <assimp/scene.h>
#include <assimp/Exporter.hpp>

#include <array>
#include <cstring>
#include <map>
#include <memory>
#include <string>

#include "core/input_error.h"

namespace viz {
namespace {

namespace fs = std::filesystem;

aiMatrix4x4 toAssimp(const Eigen::Isometry3d& X) {
  const Eigen::Matrix4d m = X.matrix();
  return aiMatrix4x4(float(m(0, 0)), float(m(0, 1)), float(m(0, 2)), float(m(0, 3)), float(m(1, 0)),
                     float(m(1, 1)), float(m(1, 2)), float(m(1, 3)), float(m(2, 0)), float(m(2, 1)),
                     float(m(2, 2)), float(m(2, 3)), 0, 0, 0, 1);
}

aiNode* newNode(const std::string& name) {
  auto* node = new aiNode(name);
  return node;
}

void addChildren(aiNode* parent, const std::vector<aiNode*>& children) {
  if (children.empty()) return;
  parent->mNumChildren = unsigned(children.size());
  parent->mChildren = new aiNode*[children.size()];
  for (size_t i = 0; i < children.size(); ++i) {
    parent->mChildren[i] = children[i];
    children[i]->mParent = parent;
  }
}

void setMeshes(aiNode* node, const std::vector<unsigned>& meshes) {
  if (meshes.empty()) return;
  node->mNumMeshes = unsigned(meshes.size());
  node->mMeshes = new unsigned[meshes.size()];
  std::copy(meshes.begin(), meshes.end(), node->mMeshes);
}

// The meshes, materials and top-level nodes of the scene being built (owned until released to the
// aiScene, so an exception on the way frees them); materials are shared by colour.
struct SceneParts {
  std::vector<aiMesh*> meshes;
  std::vector<aiMaterial*> materials;
  std::vector<aiNode*> nodes;  // each deletes its children
  std::map<std::array<float, 4>, unsigned> material_of;
  int triangles = 0;

  SceneParts() = default;
  SceneParts(const SceneParts&) = delete;
  SceneParts& operator=(const SceneParts&) = delete;
  ~SceneParts() {
    for (aiMesh* m : meshes) delete m;
    for (aiMaterial* m : materials) delete m;
    for (aiNode* n : nodes) delete n;
  }
  void release() {
    meshes.clear();
    materials.clear();
    nodes.clear();
  }

  unsigned material(const std::array<float, 4>& rgba) {
    const auto it = material_of.find(rgba);
    if (it != material_of.end()) return it->second;
    auto* m = new aiMaterial();
    const aiString name("material_" + std::to_string(materials.size()));
    m->AddProperty(&name, AI_MATKEY_NAME);
    const aiColor4D color(rgba[0], rgba[1], rgba[2], rgba[3]);
    m->AddProperty(&color, 1, AI_MATKEY_BASE_COLOR);
    m->AddProperty(&color, 1, AI_MATKEY_COLOR_DIFFUSE);
    const float metallic = 0.0f, roughness = 0.8f, opacity = rgba[3];
    m->AddProperty(&metallic, 1, AI_MATKEY_METALLIC_FACTOR);
    m->AddProperty(&roughness, 1, AI_MATKEY_ROUGHNESS_FACTOR);
    m->AddProperty(&opacity, 1, AI_MATKEY_OPACITY);
    const aiString mode(rgba[3] < 1.0f ? "BLEND" : "OPAQUE");
    m->AddProperty(&mode, AI_MATKEY_GLTF_ALPHAMODE);
    materials.push_back(m);
    return material_of[rgba] = unsigned(materials.size() - 1);
  }

  // A mesh of the given primitives (3 or 2 indices each) over the vertices they use.
  unsigned add(const std::string& name, const std::vector<render::Vertex>& vertices,
               const std::vector<std::uint32_t>& primitives, int corners, bool normals, bool colors,
               unsigned material_index) {
    std::map<std::uint32_t, unsigned> local;
    std::vector<std::uint32_t> used;
    for (const std::uint32_t v : primitives)
      if (local.emplace(v, unsigned(used.size())).second) used.push_back(v);
    auto* mesh = new aiMesh();
    mesh->mName = aiString(name);
    mesh->mPrimitiveTypes = corners == 3 ? aiPrimitiveType_TRIANGLE : aiPrimitiveType_LINE;
    mesh->mNumVertices = unsigned(used.size());
    mesh->mVertices = new aiVector3D[used.size()];
    if (normals) mesh->mNormals = new aiVector3D[used.size()];
    if (colors) mesh->mColors[0] = new aiColor4D[used.size()];
    for (size_t i = 0; i < used.size(); ++i) {
      const render::Vertex& v = vertices[used[i]];
      mesh->mVertices[i] = aiVector3D(v.position[0], v.position[1], v.position[2]);
      if (normals) mesh->mNormals[i] = aiVector3D(v.normal[0], v.normal[1], v.normal[2]);
      if (colors) mesh->mColors[0][i] = aiColor4D(v.color[0], v.color[1], v.color[2], v.color[3]);
    }
    mesh->mNumFaces = unsigned(primitives.size() / size_t(corners));
    mesh->mFaces = new aiFace[mesh->mNumFaces];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      aiFace& face = mesh->mFaces[f];
      face.mNumIndices = unsigned(corners);
      face.mIndices = new unsigned[size_t(corners)];
      for (int c = 0; c < corners; ++c) face.mIndices[c] = local.at(primitives[f * corners + c]);
    }
    mesh->mMaterialIndex = material_index;
    if (corners == 3) triangles += int(mesh->mNumFaces);
    meshes.push_back(mesh);
    return unsigned(meshes.size() - 1);
  }
};

// The meshes of one layer's batches: triangles grouped by colour (one material each, alpha the
// layer's), vertex colours kept only for triangles whose corners differ; lines likewise.
std::vector<unsigned> layerMeshes(SceneParts& parts, const std::string& name,
                                  const std::vector<render::Batch>& batches, float alpha) {
  std::vector<unsigned> out;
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
          parts.add(name, b.vertices, primitives, corners, normals, false, parts.material(rgba)));
    if (!varying.empty())
      out.push_back(parts.add(name, b.vertices, varying, corners, normals, true,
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
  aiNode* node = nullptr;
  std::uint64_t hash = 0;
  int first = 0, end = 0;
};

aiNodeAnim* visibility(const std::string& node, int first, int end, int steps, double tick_step) {
  std::vector<std::pair<double, float>> keys;
  const double a = first * tick_step, b = end * tick_step, total = steps * tick_step;
  if (first > 0)
    keys.insert(keys.end(), {{0.0, 0.0f}, {a - 1, 0.0f}, {a, 1.0f}});
  else
    keys.push_back({0.0, 1.0f});
  if (end < steps)
    keys.insert(keys.end(), {{b - 1, 1.0f}, {b, 0.0f}, {total, 0.0f}});
  else
    keys.push_back({total, 1.0f});
  auto* channel = new aiNodeAnim();
  channel->mNodeName = aiString(node);
  channel->mNumScalingKeys = unsigned(keys.size());
  channel->mScalingKeys = new aiVectorKey[keys.size()];
  for (size_t i = 0; i < keys.size(); ++i)
    channel->mScalingKeys[i] =
        aiVectorKey(keys[i].first, aiVector3D(keys[i].second, keys[i].second, keys[i].second));
  return channel;
}

}  // namespace

GltfSummary exportGltf(const pipeline::RunData& data, const augment::AugmentationResult& aug,
                       const std::vector<int>& steps, const ViewOptions& view,
                       double seconds_per_step, const fs::path& out) {
  const augment::Scene& scene = data.resources->scene;
  auto ai = std::make_unique<aiScene>();
  SceneParts parts;
  GltfSummary summary;

  // The environment, from the scene's meshes.
  std::vector<aiNode*> environment_nodes;
  for (const augment::EnvironmentMesh& m : scene.environment) {
    std::vector<render::Vertex> vertices(m.mesh.vertices.size());
    for (size_t i = 0; i < vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) vertices[i].position[k] = float(m.mesh.vertices[i][k]);
    std::vector<std::uint32_t> triangles;
    for (const Eigen::Vector3i& t : m.mesh.triangles)
      for (int k = 0; k < 3; ++k) triangles.push_back(std::uint32_t(t[k]));
    aiNode* node = newNode("environment/" + m.name);
    setMeshes(node, {parts.add(m.name, vertices, triangles, 3, false, false,
                               parts.material({m.color.x(), m.color.y(), m.color.z(), 1.0f}))});
    environment_nodes.push_back(node);
  }
  aiNode* environment = newNode("environment");
  addChildren(environment, environment_nodes);
  parts.nodes.push_back(environment);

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
      aiNode* posed = newNode(name + "/pose");
      posed->mTransformation = toAssimp(layer->X_WL);
      setMeshes(posed, layerMeshes(parts, layer->name(), batches, layer->alpha));
      aiNode* shown = newNode(name);  // identity: the animation sets its scale only
      addChildren(shown, {posed});
      parts.nodes.push_back(shown);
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

  summary.nodes = int(spans.size() + environment_nodes.size());
  summary.meshes = int(parts.meshes.size());
  summary.materials = int(parts.materials.size());
  summary.triangles = parts.triangles;

  // Hand everything to the aiScene (its destructor frees it all).
  auto* root = new aiNode("augscope");
  ai->mRootNode = root;
  // z-up to y-up: (x, y, z) -> (x, z, -y).
  root->mTransformation = aiMatrix4x4(1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1);
  std::vector<aiNode*> children{environment};
  for (const SpanNode& span : spans) children.push_back(span.node);
  addChildren(root, children);
  ai->mNumMeshes = unsigned(parts.meshes.size());
  ai->mMeshes = new aiMesh*[parts.meshes.size()];
  std::copy(parts.meshes.begin(), parts.meshes.end(), ai->mMeshes);
  ai->mNumMaterials = unsigned(parts.materials.size());
  ai->mMaterials = new aiMaterial*[parts.materials.size()];
  std::copy(parts.materials.begin(), parts.materials.end(), ai->mMaterials);
  parts.release();
  const double tick_step = 1000.0 * seconds_per_step;  // ticks are milliseconds
  std::vector<const SpanNode*> animated;
  for (const SpanNode& span : spans)
    if (span.first > 0 || span.end < int(steps.size())) animated.push_back(&span);
  if (!animated.empty()) {
    auto* anim = new aiAnimation();
    ai->mNumAnimations = 1;
    ai->mAnimations = new aiAnimation* [1] { anim };
    anim->mName = aiString("steps");
    anim->mTicksPerSecond = 1000.0;
    anim->mDuration = tick_step * double(steps.size());
    anim->mChannels = new aiNodeAnim*[animated.size()]();
    for (const SpanNode* span : animated)
      anim->mChannels[anim->mNumChannels++] = visibility(span->node->mName.C_Str(), span->first,
                                                         span->end, int(steps.size()), tick_step);
  }
  summary.animated_nodes = int(animated.size());

  // Write through a temporary name in the same folder, then rename.
  if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
  const fs::path tmp = out.parent_path() / ("." + out.filename().string() + ".tmp");
  Assimp::Exporter exporter;
  if (exporter.Export(ai.get(), "glb2", tmp.string()) != AI_SUCCESS) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw core::InputError(out, std::string("cannot write glTF: ") + exporter.GetErrorString());
  }
  fs::rename(tmp, out);
  return summary;
}

}  // namespace viz
