// Paths in a scene file resolve relative to the scene file (not the working directory), and
// `augscope info` notes every file the scene takes from outside its project folder (the folder
// holding the scene's folder), also through a symbolic link; the bundled scene has no such note.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/run_command.h"
#include "common/scene_copy.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::sourceDir;

int count(const std::string& text, const std::string& part) {
  int n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(ScenePaths, BundledSceneTakesNothingFromOutside) {
  const auto r =
      runAugscope({"info", (sourceDir() / "scenes/engine_bay.json").string(), "--no-sdf"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("outside the project folder"), std::string::npos) << r.out;
}

TEST(ScenePaths, ResolveFromTheSceneFileAndOutsideOnesAreReported) {
  const fs::path project = testing_common::freshDir("scene_paths");
  // Absolute paths into the source tree: all outside this project.
  const fs::path scene = testing_common::writeSceneCopy(project / "scenes", [&](nlohmann::json& s) {
    fs::create_directories(project / "meshes");
    fs::copy_file(sourceDir() / "assets/meshes/platform.obj", project / "meshes/platform.obj");
    // One mesh inside the project, relative to the scene file ...
    s["environment"][0]["mesh"] = "../meshes/platform.obj";
    // ... one through a link inside the project that points outside it.
    fs::create_directory_symlink(sourceDir() / "assets/meshes", project / "linked");
    s["environment"][1]["mesh"] = "../linked/front.obj";
  });
  // Run from another working directory: the relative paths still resolve from the scene file.
  const fs::path elsewhere = testing_common::freshDir("scene_paths_cwd");
  const fs::path cwd = fs::current_path();
  fs::current_path(elsewhere);
  const auto r = runAugscope({"info", fs::relative(scene, elsewhere).string(), "--no-sdf"});
  fs::current_path(cwd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  int noted = 0;
  for (std::string line; std::getline(lines, line);) {
    const bool outside = line.find("[outside the project folder") != std::string::npos;
    noted += outside;
    if (line.find("  platform ") == 0 && line.find("triangles") != std::string::npos) {
      EXPECT_FALSE(outside) << line;
    }
    if (line.find("  front ") == 0 && line.find("triangles") != std::string::npos) {
      EXPECT_TRUE(outside) << line;
    }
    if (line.find("robot ") == 0) {
      EXPECT_TRUE(outside) << line;
    }
  }
  // 6 of 7 meshes, the URDF and the examples folder.
  EXPECT_EQ(noted, 6 + 1 + 1) << r.out;
  EXPECT_EQ(count(r.out, fs::weakly_canonical(project).string() + "]"), noted) << r.out;
  fs::remove_all(project);
  fs::remove_all(elsewhere);
}

}  // namespace
