// The command-line options `render`, `video`, `inspect` and `view` share (viz/view_settings.h holds
// what they set and how it is validated).
#pragma once

#include "viz/view_settings.h"

namespace CLI {
class App;
}

namespace cli {

// The run to draw: the positional RUN, --scene, --example, --cache.
void addRunSourceOptions(CLI::App& sub, pipeline::RunSource& o);
// What is shown: --objectives, the --no-* flags of the scene's parts, --contacts, --robot-state,
// --arrow-length (export-gltf takes these and no camera).
void addShownOptions(CLI::App& sub, viz::ViewSettings& o);
// All of the above with the camera, image size and raster options (render, video, inspect, view).
void addViewOptions(CLI::App& sub, viz::ViewSettings& o);

}  // namespace cli
