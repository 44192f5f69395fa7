// Recording simulation: what `augscope simulate` and `augscope generate-scene` share to turn a
// recording script into a recording: the scene, its SDF and its robot loaded once per scene file
// (SimulationContext), and one call that runs augment::simulateRecording with the scene's rope
// settings and the default limits and prints the script's report line (and, when asked, one line
// per state).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "augment/environment_geometry.h"
#include "augment/example.h"
#include "augment/recording_script.h"
#include "augment/robot.h"
#include "augment/robot_collision.h"
#include "augment/scene.h"
#include "augment/sdf.h"

namespace pipeline {

struct SimulationContext {
  augment::Scene scene;
  augment::SignedDistanceField sdf;
  std::unique_ptr<augment::RobotModel> robot;
  // The robot's links against the exact environment: recordings get collision-free IK.
  std::unique_ptr<augment::EnvironmentGeometry> geometry;
  std::unique_ptr<augment::RobotCollision> collision;
};

// Loads the scene file, builds (or reads from `cache`; empty: no cache) its SDF, loads its robot.
SimulationContext loadSimulationContext(const std::filesystem::path& scene_file,
                                        const std::filesystem::path& cache);

// Simulates `script` in the context; `scene_ref` is the scene's path as seen from the recording's
// folder. Prints "NAME CATEGORY N states T ms" (plus `note`) and with `print_states` one line per
// state. Throws core::InputError naming the script when the simulator rejects it (nothing printed).
augment::Example simulateScript(const SimulationContext& context,
                                const augment::RecordingScript& script,
                                const std::string& scene_ref, bool print_states,
                                const std::string& note = "");

}  // namespace pipeline
