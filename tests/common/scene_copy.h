// writeSceneCopy: a copy of the bundled scene file in another folder, with every path made absolute
// (meshes, URDF, examples) so it loads from anywhere, after `modify` has changed what a test needs.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "common/run_command.h"

namespace testing_common {

inline std::filesystem::path writeSceneCopy(const std::filesystem::path& dir,
                                            const std::function<void(nlohmann::json&)>& modify) {
  const std::filesystem::path scenes = sourceDir() / "scenes";
  nlohmann::json scene = nlohmann::json::parse(slurp(scenes / "engine_bay.json"));
  for (nlohmann::json& m : scene["environment"]) {
    m["mesh"] = (scenes / m["mesh"].get<std::string>()).lexically_normal().string();
  }
  scene["robot"]["urdf"] = (scenes / scene["robot"]["urdf"].get<std::string>()).string();
  if (scene.contains("examples")) {
    scene["examples"] = (scenes / scene["examples"].get<std::string>()).string();
  }
  modify(scene);
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "engine_bay.json";
  std::ofstream(file) << scene.dump(2);
  return file;
}

}  // namespace testing_common
