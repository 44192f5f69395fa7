// Golden-image regression tests: every case of tests/golden/cases.json is rendered by the built
// `augscope render` and compared with tests/golden/expected/<name>.png by render/image_compare.h
// (the engine of `augscope compare`). AUGSCOPE_UPDATE_GOLDEN=1 rewrites the expected images
// instead. On a mismatch the actual image and the diff are left in <build>/golden-failures/ and the
// failure message names them.
//
// The tolerance tests prove the tolerances are tight enough, for every case: rendered unmodified a
// case passes, and changing the engine's colour or dropping the rope must fail; moving the camera
// by one degree must fail too. Each prints its margin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
      "augment", testing_common::examplePath(r["example"].get<std::string>()).string(),
      "-n",      std::to_string(r["n"].get<int>()),
      "--seed",  std::to_string(r["seed"].get<int>()),
      "--cache", testCacheDir(),
      "--out",   dir.string()};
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

// How far a comparison is from the tolerance's limits, for the log: the share of pixels over the
// threshold against max_fraction, and SSIM against min_ssim.
std::string margin(const render::CompareResult& r) {
  char text[160];
  std::snprintf(text, sizeof text, "%.5f of pixels over (limit %.5f), SSIM %.4f (limit %.4f)",
                r.fraction_over, r.options.max_fraction, r.ssim, r.options.min_ssim.value_or(0));
  return text;
}

// A case rendered with extra arguments and compared with its golden image.
render::CompareResult perturbed(const std::string& name, const std::vector<std::string>& extra,
                                const std::string& tag) {
  const fs::path out = testing_common::freshDir("golden_perturbed_" + name + "_" + tag) / "out.png";
  const auto r = renderCase(caseNamed(name), out, extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const render::CompareResult result = compareWithGolden(name, out);
  std::printf("%s, %s: %s %s\n", name.c_str(), tag.c_str(), result.passed ? "passes" : "fails",
              margin(result).c_str());
  fs::remove_all(out.parent_path());
  return result;
}

// Every case, each size class among them (640x360, 480x270, 320x180): rendered unmodified it
// passes (the control), and a real change must fail: the engine 32 levels less red, or no rope.
class GoldenTolerance : public ::testing::TestWithParam<std::string> {};

TEST_P(GoldenTolerance, UnmodifiedPassesAndRealChangesFail) {
  const std::string& name = GetParam();
  EXPECT_TRUE(perturbed(name, {}, "control").passed);
  const fs::path dir = testing_common::freshDir("golden_colour_" + name);
  const fs::path scene = testing_common::writeSceneCopy(dir, [](json& s) {
    for (json& m : s["environment"]) {
      if (m["name"] == "engine") m["color"] = "#7c5b2e";
    }
  });
  EXPECT_FALSE(perturbed(name, {"--scene", scene.string()}, "engine colour").passed);
  fs::remove_all(dir);
  EXPECT_FALSE(perturbed(name, {"--no-rope"}, "no rope").passed);
}

INSTANTIATE_TEST_SUITE_P(Cases, GoldenTolerance, ::testing::ValuesIn(caseNames()),
                         [](const auto& test) { return test.param; });

TEST(GoldenCamera, MovedByOneDegreeFails) {
  // step_draped_engine's camera is the scene's "engine" preset: the same preset given as an orbit
  // must match (the control), and one degree further in azimuth must not.
  const json scene = json::parse(slurp(sourceDir() / "scenes/engine_bay.json"));
  for (const json& cam : scene["cameras"]) {
    if (cam["name"] != "engine") continue;
    const Eigen::Vector3d eye(cam["eye"][0], cam["eye"][1], cam["eye"][2]);
    const Eigen::Vector3d target(cam["target"][0], cam["target"][1], cam["target"][2]);
    const Eigen::Vector3d orbit = render::Camera::orbitParameters(eye, target, {0, 0, 1});
    const double deg = 180 / M_PI;
    const auto exact = perturbed("step_draped_engine",
                                 {"--azimuth", std::to_string(orbit[0] * deg), "--elevation",
                                  std::to_string(orbit[1] * deg)},
                                 "same orbit");
    EXPECT_TRUE(exact.passed) << "the orbit round trip itself must match: " << exact.explanation();
    const auto moved = perturbed("step_draped_engine",
                                 {"--azimuth", std::to_string(orbit[0] * deg + 1.0), "--elevation",
                                  std::to_string(orbit[1] * deg)},
                                 "azimuth + 1 degree");
    EXPECT_FALSE(moved.passed) << moved.explanation();
    return;
  }
  FAIL() << "no engine camera in the scene";
}

}  // namespace
