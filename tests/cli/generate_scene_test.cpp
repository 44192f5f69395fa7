// `augscope generate-scene` end to end: three seeds (two in sanitizer builds) give at least 4
// recordings each that load and are physically consistent with the scene, two runs give the same
// bytes in every file, the written scripts re-simulate with `augscope simulate` to the same
// recordings, and bad arguments (an --out under a regular file, a negative seed, --count 0, a
// folder that is not ours) exit 2 with one line and write nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "augment/example.h"
#include "augment/mesh.h"
#include "augment/rope_sim.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "common/run_command.h"
#include "common/test_scale.h"

namespace {

namespace fs = std::filesystem;
using testing_common::lineCount;
using testing_common::runAugscope;
using testing_common::slurp;

// Every file under `dir` by relative path, with its bytes.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = slurp(e.path());
  }
  return files;
}

std::vector<fs::path> jsonFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Rope points in the tunnel under the engine body (layout.json's engine: centre, yaw, body,
// tunnel).
int pointsUnderEngine(const nlohmann::json& layout, const augment::Points& rope) {
  const nlohmann::json& e = layout.at("engine");
  const double yaw = e.at("yaw"), cx = e.at("centre")[0], cy = e.at("centre")[1];
  const double hx = 0.5 * e.at("body")[0].get<double>(), hy = 0.5 * e.at("body")[1].get<double>();
  int under = 0;
  for (const Eigen::Vector3d& p : rope) {
    const double dx = p.x() - cx, dy = p.y() - cy;
    const double x = std::cos(yaw) * dx + std::sin(yaw) * dy,
                 y = -std::sin(yaw) * dx + std::cos(yaw) * dy;
    if (std::abs(x) < hx && std::abs(y) < hy && p.z() < e.at("tunnel").get<double>()) ++under;
  }
  return under;
}

TEST(GenerateSceneCommand, SeedsGiveFourRecordingsEachReproducibly) {
  const fs::path dir = testing_common::freshDir("generate_scene");
  // Sanitizer builds: two seeds (common/test_scale.h).
  const int count = testing_common::testScale(3, 2);
  const std::vector<std::string> args = {"generate-scene", "--seed", "3", "--count",
                                         std::to_string(count)};
  auto run = [&](const fs::path& out) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", out.string()});
    return runAugscope(a);
  };
  const auto r1 = run(dir / "a");
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const auto r2 = run(dir / "b");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;

  // The same bytes, file for file; nothing staged is left behind.
  const auto a = tree(dir / "a"), b = tree(dir / "b");
  std::vector<std::string> scene_names;
  for (int seed = 3; seed < 3 + count; ++seed)
    scene_names.push_back("scene_" + std::to_string(seed));
  EXPECT_EQ(testing_common::filesIn(dir / "a"), scene_names);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs between the two runs";
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
  }

  int scenes = 0;
  for (int seed = 3; seed < 3 + count; ++seed) {
    const fs::path scene_dir = dir / "a" / ("scene_" + std::to_string(seed));
    SCOPED_TRACE(scene_dir.string());
    const augment::Scene scene = augment::loadScene(scene_dir / "scene.json");
    EXPECT_GE(scene.environment.size(), 6u);
    for (const auto& m : scene.environment)
      EXPECT_TRUE(augment::checkWatertight(m.mesh).watertight());
    const augment::SignedDistanceField sdf = augment::sceneSdf(scene, "");
    const std::vector<fs::path> examples = jsonFiles(scene_dir / "examples");
    EXPECT_GE(examples.size(), 4u);
    EXPECT_EQ(jsonFiles(scene_dir / "scripts").size(), examples.size());
    const nlohmann::json layout = nlohmann::json::parse(slurp(scene_dir / "layout.json"));
    for (const fs::path& file : examples) {
      const augment::Example example = augment::loadExample(file, scene.rope.points);
      const std::string category = example.label.at("category");
      EXPECT_EQ(augment::scenePathOf(example, file).lexically_normal(),
                (scene_dir / "scene.json").lexically_normal());
      EXPECT_TRUE(fs::exists(scene_dir / "scripts" / file.filename())) << file;
      ASSERT_GE(example.states.size(), 3u) << file;
      for (const augment::State& state : example.states) {
        const augment::RopeStats stats = augment::ropeStats(
            sdf, state.rope, scene.rope.length / (scene.rope.points - 1), scene.rope.radius);
        EXPECT_LT(stats.max_strain, 0.05) << file;
        EXPECT_GT(stats.min_sdf, -0.005) << file;
        // The rope is where the script meant it to be, in every state.
        if (category == "hanging") {
          EXPECT_EQ(stats.contacts, 0) << file;
        } else {
          EXPECT_GE(stats.contacts, 3) << file;
        }
        if (category == "under_engine") {
          EXPECT_GE(pointsUnderEngine(layout, state.rope), 3) << file;
        }
      }
    }
    ++scenes;
  }
  EXPECT_EQ(scenes, count);

  // The written scripts re-simulate to the written recordings through `augscope simulate`.
  const fs::path scene4 = dir / "a" / "scene_4";
  std::vector<std::string> sim = {"simulate"};
  for (const fs::path& s : jsonFiles(scene4 / "scripts")) sim.push_back(s.string());
  sim.insert(sim.end(), {"--out", (scene4 / "resimulated").string(), "--cache",
                         testing_common::testCacheDir()});
  const auto r3 = runAugscope(sim);
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
  for (const fs::path& file : jsonFiles(scene4 / "examples")) {
    EXPECT_TRUE(slurp(file) == slurp(scene4 / "resimulated" / file.filename())) << file;
  }
  fs::remove_all(dir);
}

TEST(GenerateSceneCommand, BadArgumentsExit2WithOneLineAndWriteNothing) {
  const fs::path dir = testing_common::freshDir("generate_scene_bad");
  std::ofstream(dir / "file") << "not a folder\n";
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "keep me\n";
  const std::vector<std::vector<std::string>> cases = {
      {"--seed", "1", "--out", (dir / "file" / "scene").string()},  // under a regular file
      {"--seed", "1", "--out", (dir / "file").string()},            // a regular file
      {"--seed", "-1", "--out", (dir / "s").string()},
      {"--seed", "1", "--count", "0", "--out", (dir / "s").string()},
      {"--seed", "1", "--out", (dir / "mine").string()},  // a folder with other files
      {"--seed", "1", "--robot", (dir / "none.urdf").string(), "--out", (dir / "s").string()},
  };
  for (const std::vector<std::string>& extra : cases) {
    std::vector<std::string> a = {"generate-scene"};
    a.insert(a.end(), extra.begin(), extra.end());
    const auto r = runAugscope(a);
    EXPECT_EQ(r.exit_code, 2) << extra[extra.size() - 1] << ": " << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
  }
  EXPECT_EQ(testing_common::filesIn(dir), (std::vector<std::string>{"file", "mine"}));
  EXPECT_EQ(testing_common::filesIn(dir / "mine"), std::vector<std::string>{"notes.txt"});
  EXPECT_EQ(slurp(dir / "file"), "not a folder\n");
  fs::remove_all(dir);
}

// A robot whose joints are locked reaches no gripper position: every script is redrawn, then
// dropped with one warning line each, and the scene fails with one error line and no output.
TEST(GenerateSceneCommand, SceneWithTooFewRecordingsExits2AndWritesNothing) {
  const fs::path dir = testing_common::freshDir("generate_scene_locked");
  fs::copy(testing_common::sourceDir() / "assets/robot", dir / "robot");
  std::string urdf = slurp(dir / "robot/bimanual.urdf");
  const std::regex limit("<limit lower=\"[^\"]*\" upper=\"[^\"]*\"");
  urdf = std::regex_replace(urdf, limit, "<limit lower=\"0\" upper=\"0.001\"");
  std::ofstream(dir / "robot/bimanual.urdf") << urdf;
  const auto r =
      runAugscope({"generate-scene", "--seed", "0", "--robot",
                   (dir / "robot/bimanual.urdf").string(), "--out", (dir / "scene").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const int scripts = 9;  // generatedScriptNames()
  EXPECT_EQ(lineCount(r.err), scripts + 1) << r.err;
  size_t dropped = 0;
  for (size_t at = r.err.find("dropped"); at != std::string::npos;
       at = r.err.find("dropped", at + 1))
    ++dropped;
  EXPECT_EQ(dropped, static_cast<size_t>(scripts)) << r.err;
  EXPECT_NE(r.err.find("only 0 of 9 recordings survived"), std::string::npos) << r.err;
  EXPECT_EQ(testing_common::filesIn(dir), std::vector<std::string>{"robot"});  // no stage left
  fs::remove_all(dir);
}

}  // namespace
