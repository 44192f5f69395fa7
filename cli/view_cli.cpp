#include "cli/view_cli.h"

#include <CLI/CLI.hpp>
#include <string>

#include "viz/contribution_arrows.h"

namespace cli {

void addRunSourceOptions(CLI::App& sub, pipeline::RunSource& o) {
  sub.add_option("run", o.run, "augmentations.json, or the folder holding it")->required();
  sub.add_option("--scene", o.scene, "Scene file (default: the one the run names)");
  sub.add_option("--example", o.example, "The original example (default: the run's source)");
  sub.add_option("--cache", o.cache, "SDF cache folder (default ~/.cache/augscope)");
}

void addShownOptions(CLI::App& sub, viz::ViewSettings& o) {
  sub.add_option("--objectives", o.objectives,
                 "Arrows to show: comma list of " + viz::arrowGroupNamesText(",", ",") +
                     ", or all, or none (default all)");
  sub.add_flag("--no-rope", o.no_rope, "Do not draw the rope (arrows and ghosts stay)");
  sub.add_flag("--no-robot", o.no_robot, "Do not draw the robot");
  sub.add_flag("--no-original", o.no_original, "Do not draw the original rope as a ghost");
  sub.add_flag("--no-target", o.no_target, "Do not draw the target transform's ghost");
  sub.add_flag("--no-workspace", o.no_workspace, "Do not draw the workspace box");
  sub.add_flag("--contacts", o.contacts,
               "Mark contact points and their support normals (yellow top face, magenta side, "
               "cyan underside; the original's as grey rings)");
  sub.add_flag("--cloud", o.cloud,
               "For a recording fitted by fit-rope: each state's depth-camera cloud as points "
               "(moved with the rope) and the spans the fit bridged in orange");
  sub.add_option("--robot-state", o.robot_state,
                 "Which state's joints the robot shows (negative: from the end; default -1)");
  sub.add_option("--arrow-length", o.arrow_length,
                 "Length of the longest arrow, metres (default 0.12; with --arrow-scale auto)");
  sub.add_option("--inset", o.inset,
                 "step, objectives: an orthographic inset, a section just in front of the rope: "
                 "top, side, front, or auto (across the dominant contact normal: side for ropes on "
                 "faces, top for ropes against walls); default off");
  sub.add_option("--arrow-scale", o.arrow_scale,
                 "auto: the longest arrow of the figure (a video's: of the augmentation) is "
                 "--arrow-length long; absolute:M: M metres per cost/m in every figure, so figures "
                 "and runs compare (default auto)");
}

void addViewOptions(CLI::App& sub, viz::ViewSettings& o) {
  addRunSourceOptions(sub, o.source);
  sub.add_option("--camera", o.camera, "Camera preset of the scene (default engine)");
  sub.add_option("--azimuth", o.azimuth_deg, "Orbit the preset: azimuth about its target, degrees");
  sub.add_option("--elevation", o.elevation_deg, "Orbit the preset: elevation, degrees");
  sub.add_option("--distance", o.distance, "Orbit the preset: distance to its target, metres");
  sub.add_option("--size", o.size, "Size of one panel, WxH (default: the preset's)");
  sub.add_option("--scale", o.scale, "Scale factor for print resolution (default 1)");
  sub.add_flag("--transparent", o.transparent, "Transparent background (PNG alpha)");
  sub.add_option(
         "--samples", o.samples,
         "Samples per pixel: 1 smooths edges by FXAA (default, fast), 4 multisamples (print "
         "figures; 2 costs as much as 4)")
      ->check(CLI::IsMember({1, 2, 4}));
  sub.add_flag("--no-fxaa", o.no_fxaa, "At 1 sample: no edge smoothing (aliased edges)");
  sub.add_option("--sdf-slice", o.sdf_slice,
                 "SDF slice: auto (through the point nearest the environment), off, or AXIS=OFFSET "
                 "such as y=0.7 (default: auto in the objectives layout, else off)");
  sub.add_option("--sdf-range", o.sdf_range,
                 "SDF colour range: the colormap spans [-R, R] metres (default 0.1)");
  sub.add_flag("--no-xray", o.no_xray,
               "Do not show the rope's hidden parts through the meshes that hide them");
  sub.add_flag("--arrows-depth-tested", o.arrows_depth_tested,
               "Let the scene hide arrows (default: arrows are drawn over everything)");
  addShownOptions(sub, o);
}

}  // namespace cli
