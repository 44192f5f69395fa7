// What `render`, `video`, `inspect`, the viewer and the Python module draw: which run, the camera
// (a scene preset plus orbit overrides), image size and scale, and what is shown. The functions
// validate and convert (core::InputError for bad values); cli/view_cli.h registers the settings as
// command-line options.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/run_data.h"
#include "render/camera.h"
#include "viz/frame_scene.h"

namespace viz {

struct ViewSettings {
  pipeline::RunSource source;
  std::string camera;  // preset name; empty: "engine" if the scene has it, else its first
  std::optional<double> azimuth_deg, elevation_deg, distance;
  std::string size;  // "WxH" of one panel; empty: the preset's (halved for multi-panel layouts)
  double scale = 1;  // multiplies the size (print resolution)
  bool transparent = false;
  int samples = 1;                 // 1: single sample smoothed by FXAA; 4: multisampling
  bool no_fxaa = false;            // at 1 sample: raw, aliased edges
  std::string objectives = "all";  // comma list of arrow groups, "all" or "none"
  std::string sdf_slice;           // empty: the layout's default (see viewOptions)
  double sdf_range = 0.1;
  bool no_rope = false, no_robot = false, no_original = false, no_target = false,
       no_workspace = false;
  bool contacts = false;
  bool cloud = false;  // a fitted recording's depth clouds and occluded spans (fit-rope)
  bool no_xray = false;
  bool arrows_depth_tested = false;
  int robot_state = -1;
  double arrow_length = 0.12;
  std::string arrow_scale = "auto";
  std::string inset = "off";  // off, auto, top, side or front (step and objectives layouts)  // or
                              // "absolute:M": M metres of arrow per cost/m, everywhere
};

// Every setting that changes what is drawn, by name (the run source's settings are left to the
// caller: --scene and --example may, --cache does not). Shard manifests record it, so shards drawn
// with different views are not merged (tests/cli/view_settings_test.cpp fails for a command-line
// option of cli/view_cli.h missing here).
nlohmann::json viewSettingsJson(const ViewSettings& o);

// The arrow groups named by a comma list ("all": every objective, robot and total).
std::vector<ArrowGroup> parseGroups(const std::string& list);
// default_slice: the SDF slice when --sdf-slice is not given ("off" for single views, "auto" for
// the objectives layout, where it is drawn in the occupancy and delta-min-distance panels).
ViewOptions viewOptions(const ViewSettings& o, const std::string& default_slice = "off");

// The camera of one panel: the preset (core::InputError naming the scene's presets if unknown),
// orbited by the overrides, at the given size times the scale. default_shrink divides the preset's
// size when no --size is given (multi-panel layouts). extra_azimuth (radians) orbits further about
// the preset's target (video orbits).
render::Camera viewCamera(const ViewSettings& o, const augment::Scene& scene,
                          int default_shrink = 1, double extra_azimuth = 0);
std::string cameraName(const ViewSettings& o, const augment::Scene& scene);

}  // namespace viz
