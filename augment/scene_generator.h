// Scene generator: a random engine-bay-like scene decided entirely by one seed, to measure the
// augmentation on scenes the method was not tuned on. A generated scene is the layout
// (augment/engine_bay_layout.h: sizes, positions and yaws jittered around the bundled bay), its
// parts as closed meshes in world coordinates, the scene file's JSON (the keys and settings of
// scenes/engine_bay.json: same robot and base pose, workspace, SDF extent, solver, cameras,
// colours) and one recording script per generated category (augment/generated_scripts.h).
// generateScene() is a pure function of the seed; all randomness comes from augment::Rng.
//
// Paths in the scene JSON are relative to the scene file, for the folder `augscope
// generate-scene` writes: meshes/NAME.obj, robot/bimanual.urdf (a copy of the robot), examples/.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "augment/engine_bay_layout.h"
#include "augment/recording_script.h"

namespace augment {

struct GeneratedScene {
  std::uint64_t seed = 0;
  EngineBayLayout layout;
  std::vector<BayPart> parts;
  nlohmann::ordered_json scene;          // the scene file (loadScene's format)
  std::vector<RecordingScript> scripts;  // draw 0 of every category that has one
};

GeneratedScene generateScene(std::uint64_t seed);

// The scene's relative paths (see above) and name.
std::string generatedMeshPath(const std::string& part);  // "meshes/PART.obj"
constexpr const char* kGeneratedRobotUrdf = "robot/bimanual.urdf";
std::string generatedSceneName(std::uint64_t seed);  // "engine_bay_seed<seed>"

// The layout's numbers (written beside the scene as layout.json, for reading; not loaded back).
nlohmann::ordered_json layoutJson(const EngineBayLayout& layout, std::uint64_t seed);

// JSON text in the style of scenes/engine_bay.json: one key per line, short arrays and objects on
// one line, arrays of arrays or objects one element per line; numbers in shortest round-trip form.
std::string jsonFileText(const nlohmann::ordered_json& j);

}  // namespace augment
