// Golden-image regression tests: every case of tests/golden/cases.json is rendered by the built
// `augscope render` and compared with tests/golden/expected/<name>.png by render/image_compare.h
// (the engine of `augscope compare`). AUGSCOPE_UPDATE_GOLDEN=1 rewrites the expected images
// instead. On a mismatch the actual image and the diff are left in <build>/golden-failures/ and the
// failure message names them.
//
// The perturbation tests prove the tolerances are tight enough: moving the camera by one degree,
// changing the engine's colour, or dropping the rope must each fail the comparison.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/run_command.h"
#include "common/scene_copy.h"
#include "render/camera.h"
#include "render/image_compare.h"
#include "render/image_io.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

fs::path goldenDir() {
  return sourceDir() / "tests/golden";
}
fs::path workDir() {
  return fs::path(AUGSCOPE_TEST_CACHE_PATH) / "golden";
}
fs::path failureDir() {
  return fs::path(AUGSCOPE_TEST_CACHE_PATH).parent_path() / "golden-failures";
}
using testing_common::testCacheDir;

const json& cases() {
  static const json j = json::parse(slurp(goldenDir() / "cases.json"));
  return j;
}

render::CompareOptions tolerance() {
  const json& t = cases()["tolerance"];
  render::CompareOptions o;
  o.threshold = t["threshold"];
  o.max_fraction = t["max_fraction"];
  o.shift_radius = t["shift"];
  o.min_ssim = t["min_ssim"].get<double>();
  return o;
}

// The run folder for a named run, made once per process (augment is deterministic, so every
// process makes the same one; each uses its own folder so parallel ctest jobs do not collide).
fs::path runFolder(const std::string& name) {
  static std::map<std::string, fs::path> made;
  if (made.count(name)) return made[name];
  const json& r = cases()["runs"][name];
  const fs::path dir = testing_common::freshDir("golden_run_" + name);
  std::vector<std::string> args = {
      "augment",
      (sourceDir() / "assets/examples" / (r["example"].get<std::string>() + ".json")).string(),
      "-n",
      std::to_string(r["n"].get<int>()),
      "--seed",
      std::to_string(r["seed"].get<int>()),
      "--cache",
      testCacheDir(),
      "--out",
      dir.string()};
  if (r.contains("solver")) args.insert(args.end(), {"--solver", r["solver"]});
  const auto result = runAugscope(args);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return made[name] = dir;
}

const json& caseNamed(const std::string& name) {
  for (const json& c : cases()["cases"]) {
    if (c["name"] == name) return c;
  }
  throw std::runtime_error("no golden case " + name);
}

// Renders a case (with extra arguments) to `out`; returns the command's result.
testing_common::CommandResult renderCase(const json& c, const fs::path& out,
                                         const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"render", runFolder(c["run"]).string(), "--cache",
                                   testCacheDir()};
  for (const json& a : c["args"]) args.push_back(a);
  for (const json& other : c.value("with", json::array())) {
    args.insert(args.end(), {"--with", runFolder(other).string()});
  }
  args.insert(args.end(), extra.begin(), extra.end());
  args.insert(args.end(), {"--out", out.string()});
  return runAugscope(args);
}

render::CompareResult compareWithGolden(const std::string& name, const fs::path& actual) {
  return render::compareImageFiles(goldenDir() / "expected" / (name + ".png"), actual, tolerance());
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, MatchesExpectedImage) {
  const json& c = caseNamed(GetParam());
  fs::create_directories(workDir());
  const fs::path actual = testing_common::freshDir("golden_" + GetParam()) / (GetParam() + ".png");
  const auto r = renderCase(c, actual);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path expected = goldenDir() / "expected" / (GetParam() + ".png");
  if (std::getenv("AUGSCOPE_UPDATE_GOLDEN")) {
    fs::copy_file(actual, expected, fs::copy_options::overwrite_existing);
    GTEST_SKIP() << "updated " << expected;
  }
  ASSERT_TRUE(fs::exists(expected)) << expected << " is missing: run with AUGSCOPE_UPDATE_GOLDEN=1";
  const render::CompareResult result = compareWithGolden(GetParam(), actual);
  if (!result.passed) {
    fs::create_directories(failureDir());
    const fs::path kept = failureDir() / (GetParam() + "_actual.png");
    const fs::path diff = failureDir() / (GetParam() + "_diff.png");
    fs::copy_file(actual, kept, fs::copy_options::overwrite_existing);
    if (!result.diff.empty()) render::writePng(diff, result.diff);
    ADD_FAILURE() << GetParam() << ": " << result.explanation() << "\n  actual: " << kept
                  << "\n  diff:   " << diff << "\n  expected: " << expected;
  }
  fs::remove_all(actual.parent_path());
}

std::vector<std::string> caseNames() {
  std::vector<std::string> names;
  for (const json& c : cases()["cases"]) names.push_back(c["name"]);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Cases, Golden, ::testing::ValuesIn(caseNames()),
                         [](const auto& test) { return test.param; });

// Perturbations of the first case that must NOT match its golden image.
class GoldenTolerance : public ::testing::Test {
 protected:
  static render::CompareResult perturbed(const std::vector<std::string>& extra,
                                         const std::string& tag) {
    const json& c = caseNamed("step_draped_engine");
    const fs::path out = testing_common::freshDir("golden_perturbed_" + tag) / "perturbed.png";
    const auto r = renderCase(c, out, extra);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const render::CompareResult result = compareWithGolden("step_draped_engine", out);
    fs::remove_all(out.parent_path());
    return result;
  }
};

TEST_F(GoldenTolerance, CameraMovedByOneDegreeFails) {
  // The case's camera is the scene's "engine" preset; orbit it one degree further in azimuth.
  const json scene = json::parse(slurp(sourceDir() / "scenes/engine_bay.json"));
  for (const json& cam : scene["cameras"]) {
    if (cam["name"] != "engine") continue;
    const Eigen::Vector3d eye(cam["eye"][0], cam["eye"][1], cam["eye"][2]);
    const Eigen::Vector3d target(cam["target"][0], cam["target"][1], cam["target"][2]);
    const Eigen::Vector3d orbit = render::Camera::orbitParameters(eye, target, {0, 0, 1});
    const double deg = 180 / M_PI;
    const auto exact = perturbed({"--azimuth", std::to_string(orbit[0] * deg), "--elevation",
                                  std::to_string(orbit[1] * deg)},
                                 "same");
    EXPECT_TRUE(exact.passed) << "the orbit round trip itself must match: " << exact.explanation();
    const auto moved = perturbed({"--azimuth", std::to_string(orbit[0] * deg + 1.0), "--elevation",
                                  std::to_string(orbit[1] * deg)},
                                 "camera");
    EXPECT_FALSE(moved.passed) << moved.explanation();
    return;
  }
  FAIL() << "no engine camera in the scene";
}

TEST_F(GoldenTolerance, EngineColourChangeFails) {
  // A copy of the scene with the engine 32 levels less red.
  const fs::path dir = testing_common::freshDir("golden_colour");
  const fs::path scene = testing_common::writeSceneCopy(dir, [](json& s) {
    for (json& m : s["environment"]) {
      if (m["name"] == "engine") m["color"] = "#7c5b2e";
    }
  });
  const auto result = perturbed({"--scene", scene.string()}, "colour");
  EXPECT_FALSE(result.passed) << result.explanation();
  fs::remove_all(dir);
}

TEST_F(GoldenTolerance, DroppingTheRopeFails) {
  const auto result = perturbed({"--no-rope"}, "rope");
  EXPECT_FALSE(result.passed) << result.explanation();
}

}  // namespace
