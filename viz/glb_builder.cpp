#include "viz/glb_builder.h"

#include <algorithm>

namespace viz {
namespace {

constexpr int kFloat = 5126, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kLines = 1, kTriangles = 4;

void appendU32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out += char((v >> (8 * k)) & 0xff);  // little-endian
}

}  // namespace

GlbBuilder::GlbBuilder() {
  json_["asset"] = {{"version", "2.0"}, {"generator", "augscope"}};
  json_["scene"] = 0;
  json_["scenes"] = nlohmann::json::array({{{"nodes", nlohmann::json::array()}}});
  for (const char* key : {"nodes", "meshes", "materials", "accessors", "bufferViews"})
    json_[key] = nlohmann::json::array();
}

int GlbBuilder::addAccessor(const void* data, size_t bytes, int component_type, size_t count,
                            const char* type, std::optional<int> target, nlohmann::json extra) {
  bin_.append((4 - bin_.size() % 4) % 4, '\0');
  nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
  if (target) view["target"] = *target;
  bin_.append(static_cast<const char*>(data), bytes);
  json_["bufferViews"].push_back(std::move(view));
  nlohmann::json accessor = {{"bufferView", json_["bufferViews"].size() - 1},
                             {"componentType", component_type},
                             {"count", count},
                             {"type", type}};
  if (extra.is_object()) accessor.update(extra);
  json_["accessors"].push_back(std::move(accessor));
  return int(json_["accessors"].size() - 1);
}

int GlbBuilder::addMaterial(const std::string& name, const std::array<float, 4>& rgba,
                            float metallic, float roughness, bool alpha_blend) {
  json_["materials"].push_back(
      {{"name", name},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", rgba}, {"metallicFactor", metallic}, {"roughnessFactor", roughness}}},
       {"alphaMode", alpha_blend ? "BLEND" : "OPAQUE"}});
  return int(json_["materials"].size() - 1);
}

int GlbBuilder::addMesh(const std::string& name, const std::vector<GlbPrimitive>& primitives) {
  nlohmann::json out = nlohmann::json::array();
  for (const GlbPrimitive& p : primitives) {
    Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
    if (!p.positions.empty()) lo = hi = p.positions[0];
    for (const Eigen::Vector3f& v : p.positions) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    nlohmann::json attributes;
    attributes["POSITION"] =
        addAccessor(p.positions.data(), p.positions.size() * sizeof(Eigen::Vector3f), kFloat,
                    p.positions.size(), "VEC3", kArrayBuffer,
                    {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}});
    if (!p.normals.empty())
      attributes["NORMAL"] =
          addAccessor(p.normals.data(), p.normals.size() * sizeof(Eigen::Vector3f), kFloat,
                      p.normals.size(), "VEC3", kArrayBuffer);
    if (!p.colors.empty())
      attributes["COLOR_0"] =
          addAccessor(p.colors.data(), p.colors.size() * sizeof(Eigen::Vector4f), kFloat,
                      p.colors.size(), "VEC4", kArrayBuffer);
    nlohmann::json primitive = {
        {"attributes", attributes},
        {"indices", addAccessor(p.indices.data(), p.indices.size() * sizeof(std::uint32_t),
                                kUnsignedInt, p.indices.size(), "SCALAR", kElementArrayBuffer)},
        {"mode", p.lines ? kLines : kTriangles}};
    if (p.material >= 0) primitive["material"] = p.material;
    out.push_back(std::move(primitive));
  }
  json_["meshes"].push_back({{"name", name}, {"primitives", out}});
  return int(json_["meshes"].size() - 1);
}

int GlbBuilder::addNode(const std::string& name, int parent, std::optional<int> mesh,
                        std::optional<Eigen::Matrix4f> matrix) {
  nlohmann::json node = {{"name", name}};
  if (mesh) node["mesh"] = *mesh;
  if (matrix && !matrix->isIdentity(0.0f))
    node["matrix"] = std::vector<float>(matrix->data(), matrix->data() + 16);  // column-major
  json_["nodes"].push_back(std::move(node));
  const int index = int(json_["nodes"].size() - 1);
  if (parent < 0)
    json_["scenes"][0]["nodes"].push_back(index);
  else
    json_["nodes"][size_t(parent)]["children"].push_back(index);
  return index;
}

void GlbBuilder::addScaleAnimation(const std::string& name, const std::vector<ScaleTrack>& tracks) {
  nlohmann::json channels = nlohmann::json::array(), samplers = nlohmann::json::array();
  for (const ScaleTrack& t : tracks) {
    std::vector<Eigen::Vector3f> scales;
    for (const float s : t.scales) scales.push_back(Eigen::Vector3f::Constant(s));
    float lo = t.times.empty() ? 0.0f : t.times.front(), hi = lo;
    for (const float time : t.times) {
      lo = std::min(lo, time);
      hi = std::max(hi, time);
    }
    const int input = addAccessor(
        t.times.data(), t.times.size() * sizeof(float), kFloat, t.times.size(), "SCALAR",
        std::nullopt, {{"min", nlohmann::json::array({lo})}, {"max", nlohmann::json::array({hi})}});
    const int output = addAccessor(scales.data(), scales.size() * sizeof(Eigen::Vector3f), kFloat,
                                   scales.size(), "VEC3", std::nullopt);
    channels.push_back(
        {{"sampler", samplers.size()}, {"target", {{"node", t.node}, {"path", "scale"}}}});
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
  }
  json_["animations"].push_back({{"name", name}, {"channels", channels}, {"samplers", samplers}});
}

std::string GlbBuilder::bytes() const {
  nlohmann::json json = json_;
  for (const char* key : {"materials", "meshes", "accessors", "bufferViews"})
    if (json[key].empty()) json.erase(key);  // glTF forbids empty arrays
  const size_t bin_size = bin_.size() + (4 - bin_.size() % 4) % 4;
  if (bin_size > 0) json["buffers"] = {{{"byteLength", bin_size}}};
  std::string text = json.dump();
  text.append((4 - text.size() % 4) % 4, ' ');

  // The binary chunk is appended straight from bin_: it is most of the file.
  std::string out;
  out.reserve(12 + 8 + text.size() + 8 + bin_size);
  out += "glTF";
  appendU32(out, 2);
  appendU32(out, std::uint32_t(12 + 8 + text.size() + (bin_size == 0 ? 0 : 8 + bin_size)));
  appendU32(out, std::uint32_t(text.size()));
  out += "JSON";
  out += text;
  if (bin_size > 0) {
    appendU32(out, std::uint32_t(bin_size));
    out.append("BIN\0", 4);
    out += bin_;
    out.append(bin_size - bin_.size(), '\0');
  }
  return out;
}

}  // namespace viz
