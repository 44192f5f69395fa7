#include "viz/view_settings.h"

#include <cmath>
#include <sstream>

#include "core/input_error.h"

namespace viz {

nlohmann::json viewSettingsJson(const ViewSettings& o) {
  const auto optional = [](const std::optional<double>& x) {
    return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
  };
  return {{"camera", o.camera},
          {"azimuth", optional(o.azimuth_deg)},
          {"elevation", optional(o.elevation_deg)},
          {"distance", optional(o.distance)},
          {"size", o.size},
          {"scale", o.scale},
          {"transparent", o.transparent},
          {"samples", o.samples},
          {"no_fxaa", o.no_fxaa},
          {"objectives", o.objectives},
          {"sdf_slice", o.sdf_slice},
          {"sdf_range", o.sdf_range},
          {"no_rope", o.no_rope},
          {"no_robot", o.no_robot},
          {"no_original", o.no_original},
          {"no_target", o.no_target},
          {"no_workspace", o.no_workspace},
          {"contacts", o.contacts},
          {"cloud", o.cloud},
          {"no_xray", o.no_xray},
          {"arrows_depth_tested", o.arrows_depth_tested},
          {"robot_state", o.robot_state},
          {"arrow_length", o.arrow_length},
          {"arrow_scale", o.arrow_scale},
          {"inset", o.inset}};
}

std::vector<ArrowGroup> parseGroups(const std::string& list) {
  std::vector<ArrowGroup> groups;
  if (list == "none") return groups;
  if (list == "all") {
    for (int i = 0; i < kArrowGroupCount; ++i) groups.push_back(static_cast<ArrowGroup>(i));
    return groups;
  }
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const std::optional<ArrowGroup> g = arrowGroupFromName(name);
    if (!g) {
      throw core::InputError("--objectives names '" + name + "', expected " +
                             arrowGroupNamesText(", ", ", ") + ", all or none");
    }
    groups.push_back(*g);
  }
  if (groups.empty()) throw core::InputError("--objectives is empty");
  return groups;
}

ViewOptions viewOptions(const ViewSettings& o, const std::string& default_slice) {
  ViewOptions v;
  v.groups = parseGroups(o.objectives);
  v.sdf = parseSdfSlice(o.sdf_slice.empty() ? default_slice : o.sdf_slice);
  if (!(o.sdf_range > 0 && o.sdf_range < 10)) {
    throw core::InputError("--sdf-range must be in (0, 10) metres");
  }
  v.sdf.range = o.sdf_range;
  v.rope = !o.no_rope;
  v.robot = !o.no_robot;
  v.original_ghost = !o.no_original;
  v.target_ghost = !o.no_target;
  v.workspace = !o.no_workspace;
  v.contacts = o.contacts;
  v.cloud = o.cloud;
  v.xray = !o.no_xray;
  v.arrows_on_top = !o.arrows_depth_tested;
  v.robot_state = o.robot_state;
  if (!(o.arrow_length > 0 && o.arrow_length < 10)) {
    throw core::InputError("--arrow-length must be in (0, 10) metres");
  }
  v.arrow_length = o.arrow_length;
  if (o.arrow_scale != "auto") {
    const std::string prefix = "absolute:";
    double metres = 0;
    std::size_t used = 0;
    try {
      if (o.arrow_scale.rfind(prefix, 0) == 0) {
        metres = std::stod(o.arrow_scale.substr(prefix.size()), &used);
      }
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != o.arrow_scale.size() - prefix.size() ||
        !(metres > 0 && metres < 1e6)) {
      throw core::InputError("--arrow-scale is '" + o.arrow_scale +
                             "', expected auto or absolute:M with M in (0, 1e6) metres per cost/m "
                             "(e.g. absolute:0.5)");
    }
    v.arrow_scales = {metres, metres};
  }
  v.inset = parseInsetView(o.inset);
  return v;
}

std::string cameraName(const ViewSettings& o, const augment::Scene& scene) {
  if (!o.camera.empty()) return o.camera;
  if (scene.camera("engine")) return "engine";
  if (scene.cameras.empty()) throw core::InputError(scene.file, "has no camera presets");
  return scene.cameras.front().name;
}

render::Camera viewCamera(const ViewSettings& o, const augment::Scene& scene, int default_shrink,
                          double extra_azimuth) {
  const std::string name = cameraName(o, scene);
  const augment::CameraPreset* preset = scene.camera(name);
  if (!preset) {
    std::string names;
    for (const augment::CameraPreset& c : scene.cameras)
      names += (names.empty() ? "" : ", ") + c.name;
    throw core::InputError(scene.file, "has no camera '" + name + "' (it has " + names + ")");
  }
  int width = preset->width / default_shrink, height = preset->height / default_shrink;
  if (!o.size.empty()) {
    char x = 0;
    std::istringstream in(o.size);
    std::string rest;
    if (!(in >> width >> x >> height) || x != 'x' || (in >> rest) || width < 16 || height < 16 ||
        width > 16384 || height > 16384) {
      throw core::InputError("--size is '" + o.size + "', expected WxH such as 1280x720");
    }
  }
  if (!(o.scale > 0 && o.scale <= 8)) throw core::InputError("--scale must be in (0, 8]");
  // Even sizes: video encoders need them, and they cost nothing in a figure.
  width = std::max(16, static_cast<int>(std::lround(width * o.scale)) / 2 * 2);
  height = std::max(16, static_cast<int>(std::lround(height * o.scale)) / 2 * 2);
  const double fov = preset->fov_y_deg;
  if (!o.azimuth_deg && !o.elevation_deg && !o.distance && extra_azimuth == 0) {
    return render::Camera::lookAt(preset->eye, preset->target, preset->up, fov, width, height);
  }
  const Eigen::Vector3d orbit =
      render::Camera::orbitParameters(preset->eye, preset->target, preset->up);
  constexpr double kDeg = M_PI / 180;
  const double az = (o.azimuth_deg ? *o.azimuth_deg * kDeg : orbit[0]) + extra_azimuth;
  const double el = o.elevation_deg ? *o.elevation_deg * kDeg : orbit[1];
  const double dist = o.distance ? *o.distance : orbit[2];
  if (!(dist > 0) || std::abs(el) >= 89.9 * kDeg) {
    throw core::InputError("--distance must be > 0 and --elevation within (-90, 90) degrees");
  }
  return render::Camera::orbit(preset->target, az, el, dist, preset->up, fov, width, height);
}

}  // namespace viz
