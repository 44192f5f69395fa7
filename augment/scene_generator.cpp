#include "augment/scene_generator.h"

#include "augment/generated_scripts.h"
#include "augment/seeds.h"

namespace augment {
namespace {

using json = nlohmann::ordered_json;

json xyz(double x, double y, double z) {
  return json::array({x, y, z});
}
json xy(const Eigen::Vector2d& v) {
  return json::array({v.x(), v.y()});
}

json camera(const char* name, json eye, json target, double fov, const json& up = nullptr) {
  json c;
  c["name"] = name;
  c["eye"] = std::move(eye);
  c["target"] = std::move(target);
  if (!up.is_null()) c["up"] = up;
  c["fov_y_deg"] = fov;
  c["width"] = 1280;
  c["height"] = 720;
  return c;
}

// Everything but the environment is scenes/engine_bay.json's, so results compare across scenes.
json sceneJson(const std::vector<BayPart>& parts, std::uint64_t seed) {
  json environment = json::array();
  for (const BayPart& p : parts) {
    environment.push_back(
        {{"name", p.name}, {"mesh", generatedMeshPath(p.name)}, {"color", p.color}});
  }
  json s;
  s["name"] = generatedSceneName(seed);
  s["environment"] = environment;
  s["workspace"] = {{"min", xyz(-0.5, 0.15, 0.0)}, {"max", xyz(0.5, 1.2, 0.8)}};
  s["transform_bounds"] = {{"translation_min", xyz(-0.25, -0.25, -0.25)},
                           {"translation_max", xyz(0.25, 0.25, 0.25)},
                           {"rotation_min", xyz(-0.5, -0.5, -0.5)},
                           {"rotation_max", xyz(0.5, 0.5, 0.5)}};
  s["weights"] = {{"bbox", 0.05}, {"valid", 1.0}, {"occupancy", 1.0}, {"delta_min_distance", 0.1}};
  s["solver"] = {{"outer_steps", 5},
                 {"inner_steps", 25},
                 {"inner_steps_last", 50},
                 {"step_size", 0.3},
                 {"step_decay", 0.95},
                 {"inner_stop", 3e-4},
                 {"outer_stop", 1e-3},
                 {"gradient_clip_translation", 0.1},
                 {"gradient_clip_rotation", 0.3},
                 {"gaussian_sigma_position", 0.03},
                 {"gaussian_sigma_joint", 0.05}};
  s["occupancy"] = {
      {"contact_margin", 0.005}, {"penetration_tolerance", 0.003}, {"points_per_segment", 5}};
  s["valid"] = {{"max_tilt", 0.35}, {"threshold", 0.04}};
  s["acceptance"] = {{"max_occupancy_flips", 8},
                     {"max_bbox_violation", 0.02},
                     {"max_delta_min_distance", 0.055},
                     {"max_ik_error", 0.005}};
  s["sdf"] = {{"resolution", 0.01}, {"min", xyz(-0.6, 0.0, -0.1)}, {"max", xyz(0.6, 1.9, 0.8)}};
  s["rope"] = {{"points", 25}, {"length", 0.8}, {"radius", 0.01}};
  s["robot"] = {{"urdf", kGeneratedRobotUrdf},
                {"base_pose", {{"xyz", xyz(0.0, -0.15, -0.6)}, {"rpy", xyz(0.0, 0.0, 0.0)}}},
                {"grippers", json::array({{{"link", "left_tool"}, {"rope_index", 0}},
                                          {{"link", "right_tool"}, {"rope_index", 24}}})}};
  s["cameras"] = json::array(
      {camera("front", xyz(0.0, 0.05, 1.45), xyz(0.0, 0.8, 0.1), 45),
       camera("side", xyz(1.5, 0.45, 0.85), xyz(0.0, 0.75, 0.2), 45),
       camera("top", xyz(0.0, 0.75, 2.3), xyz(0.0, 0.75, 0.0), 45, json::array({0, 1, 0})),
       camera("engine", xyz(0.62, 1.38, 0.98), xyz(0.0, 0.72, 0.28), 40)});
  s["colors"] = {{"background", xyz(1.0, 1.0, 1.0)},
                 {"rope_first", "#000099"},
                 {"rope_last", "#5555ff"},
                 {"gripper", xyz(0.2, 0.75, 0.2)},
                 {"robot", xyz(0.72, 0.72, 0.75)}};
  s["examples"] = "examples";
  return s;
}

json boxJson(const StandingBox& b) {
  return {{"centre", xy(b.centre)}, {"yaw", b.yaw}, {"half", xy(b.half)}, {"top", b.top}};
}

std::string compact(const json& j) {
  if (j.is_array()) {
    std::string s = "[";
    for (size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + compact(j[i]);
    return s + "]";
  }
  if (j.is_object()) {
    std::string s = "{";
    bool first = true;
    for (const auto& [key, value] : j.items()) {
      s += (first ? "" : ", ") + json(key).dump() + ": " + compact(value);
      first = false;
    }
    return s + "}";
  }
  return j.dump();
}

// `used` is how many columns the line already holds before the value.
void writeValue(std::string& out, const json& j, int indent, size_t used) {
  const std::string flat = compact(j);
  const bool container = j.is_array() || j.is_object();
  if (!container || (indent > 0 && used + flat.size() <= 100)) {
    out += flat;
    return;
  }
  const std::string pad(indent + 2, ' ');
  out += j.is_array() ? "[\n" : "{\n";
  size_t i = 0;
  for (const auto& [key, value] : j.items()) {
    out += pad;
    size_t line = pad.size();
    if (j.is_object()) {
      const std::string k = json(key).dump() + ": ";
      out += k;
      line += k.size();
    }
    writeValue(out, value, indent + 2, line);
    out += ++i < j.size() ? ",\n" : "\n";
  }
  out += std::string(indent, ' ') + (j.is_array() ? "]" : "}");
}

}  // namespace

std::string generatedMeshPath(const std::string& part) {
  return "meshes/" + part + ".obj";
}

std::string generatedSceneName(std::uint64_t seed) {
  return "engine_bay_seed" + std::to_string(seed);
}

GeneratedScene generateScene(std::uint64_t seed) {
  GeneratedScene g;
  g.seed = seed;
  Rng rng(splitmix64(seed ^ fnv1a64("engine_bay_layout")));
  g.layout = drawLayout(rng);
  g.parts = bayParts(g.layout);
  g.scene = sceneJson(g.parts, seed);
  for (const std::string& name : generatedScriptNames()) {
    if (auto script = generateScript(g.layout, g.parts, seed, name, 0)) {
      g.scripts.push_back(std::move(*script));
    }
  }
  return g;
}

nlohmann::ordered_json layoutJson(const EngineBayLayout& l, std::uint64_t seed) {
  json j;
  j["seed"] = seed;
  j["platform"] = {{"half_width", l.platform.half_width},
                   {"y_min", l.platform.y_min},
                   {"y_max", l.platform.y_max},
                   {"thickness", l.platform.thickness}};
  j["front"] = {{"y", l.front.y}, {"depth", l.front.depth}, {"height", l.front.height}};
  j["engine"] = {{"centre", xy(l.engine.centre)},
                 {"yaw", l.engine.yaw},
                 {"body", xyz(l.engine.body.x(), l.engine.body.y(), l.engine.body.z())},
                 {"tunnel", l.engine.tunnel},
                 {"tab_height", l.engine.tab_height},
                 {"tab", xy(l.engine.tab)}};
  j["tank"] = {{"box", boxJson(l.tank.box)},
               {"tube_offset", xy(l.tank.tube_offset)},
               {"tube_radius", l.tank.tube_radius},
               {"tube_height", l.tank.tube_height}};
  j["alternator"] = boxJson(l.alternator);
  j["pulley"] = {{"plate_x", l.pulley.plate_x},
                 {"y", l.pulley.y},
                 {"z", l.pulley.z},
                 {"radius", l.pulley.radius},
                 {"length", l.pulley.length}};
  j["hood"] = {{"present", l.hood.present},
               {"lower_y", l.hood.lower_y},
               {"lower_z", l.hood.lower_z},
               {"upper_y", l.hood.upper_y},
               {"angle", l.hood.angle}};
  return j;
}

std::string jsonFileText(const nlohmann::ordered_json& j) {
  std::string out;
  writeValue(out, j, 0, 0);
  return out + "\n";
}

}  // namespace augment
