// Scene loading: the bundled scene loads, and every kind of bad input gives a one-line
// core::InputError naming the file and the key path.
#include "augment/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include <functional>
#include <nlohmann/json.hpp>

#include "common/run_command.h"
#include "core/input_error.h"

namespace {

namespace fs = std::filesystem;

using testing_common::sourceDir;

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// A closed unit cube (12 triangles, outward winding).
const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
    "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

class SceneFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("augscope_scene_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    writeText(dir_ / "cube.obj", kCubeObj);
    writeText(dir_ / "empty.obj", "# nothing\n");
    scene_ = {
        {"name", "test"},
        {"environment",
         {{{"name", "cube"}, {"mesh", "cube.obj"}, {"pose", {{"xyz", {0, 0.5, 0}}}}}}},
        {"workspace", {{"min", {-1, -1, 0}}, {"max", {1, 1, 1}}}},
        {"robot",
         {{"urdf", "robot.urdf"},
          {"grippers",
           {{{"link", "left_tool"}, {"rope_index", 0}},
            {{"link", "right_tool"}, {"rope_index", 24}}}}}},
        {"cameras", {{{"name", "front"}, {"eye", {0, -1, 1}}, {"target", {0, 0, 0}}}}},
    };
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes the (possibly mutated) scene and returns the error message of loading it ("" if none).
  std::string loadError() {
    writeText(dir_ / "scene.json", scene_.dump());
    try {
      augment::loadScene(dir_ / "scene.json");
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  nlohmann::json scene_;
};

TEST_F(SceneFileTest, MinimalSceneLoadsWithPaperDefaults) {
  writeText(dir_ / "scene.json", scene_.dump());
  const augment::Scene s = augment::loadScene(dir_ / "scene.json");
  ASSERT_EQ(s.environment.size(), 1u);
  EXPECT_EQ(s.environment[0].mesh.triangles.size(), 12u);
  // The pose is applied: the cube's vertices are shifted by 0.5 in y.
  const augment::Aabb b = augment::bounds(s.environment[0].mesh);
  EXPECT_DOUBLE_EQ(b.min.y(), 0.5);
  EXPECT_DOUBLE_EQ(b.max.y(), 1.5);
  EXPECT_DOUBLE_EQ(s.weights[augment::kBboxObjective], 0.05);
  EXPECT_DOUBLE_EQ(s.weights[augment::kValidObjective], 1.0);
  EXPECT_DOUBLE_EQ(s.weights[augment::kOccupancyObjective], 1.0);
  EXPECT_DOUBLE_EQ(s.weights[augment::kDeltaMinDistanceObjective], 0.1);
  EXPECT_EQ(s.robot.urdf, (dir_ / "robot.urdf").lexically_normal());
  EXPECT_EQ(s.robot.grippers[1].rope_index, 24);
  ASSERT_NE(s.camera("front"), nullptr);
  EXPECT_EQ(s.camera("nope"), nullptr);
}

TEST_F(SceneFileTest, RpyPoseFollowsUrdfConvention) {
  scene_["environment"][0]["pose"] = {{"xyz", {0, 0, 0}}, {"rpy", {0, 0, M_PI / 2}}};
  writeText(dir_ / "scene.json", scene_.dump());
  const augment::Scene s = augment::loadScene(dir_ / "scene.json");
  // A yaw of +90 degrees maps +x to +y: the unit cube [0,1]^3 goes to x in [-1,0], y in [0,1].
  const augment::Aabb b = augment::bounds(s.environment[0].mesh);
  EXPECT_NEAR(b.min.x(), -1, 1e-12);
  EXPECT_NEAR(b.max.x(), 0, 1e-12);
  EXPECT_NEAR(b.min.y(), 0, 1e-12);
}

struct BadCase {
  const char* name;
  std::function<void(nlohmann::json&)> mutate;
  const char* expected;  // substring of the one-line message
};

class BadSceneTest : public SceneFileTest, public ::testing::WithParamInterface<BadCase> {};

TEST_P(BadSceneTest, GivesOneLineErrorNamingFileAndKey) {
  GetParam().mutate(scene_);
  const std::string message = loadError();
  EXPECT_NE(message.find("scene.json: "), std::string::npos) << message;
  EXPECT_NE(message.find(GetParam().expected), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    AllCases, BadSceneTest,
    ::testing::Values(
        BadCase{"UnknownKey", [](auto& j) { j["weightz"] = 1; }, "weightz is an unknown key"},
        BadCase{"UnknownNestedKey",
                [](auto& j) {
                  j["weights"] = {{"bbx", 1}};
                },
                "weights.bbx is an unknown key"},
        BadCase{"MissingWorkspace", [](auto& j) { j.erase("workspace"); }, "workspace is missing"},
        BadCase{"MissingGripperLink", [](auto& j) { j["robot"]["grippers"][1].erase("link"); },
                "robot.grippers[1].link is missing"},
        BadCase{"WrongType", [](auto& j) { j["workspace"]["min"] = "low"; },
                "workspace.min is string, expected an array"},
        BadCase{"WrongLength",
                [](auto& j) {
                  j["workspace"]["min"] = {0, 0};
                },
                "workspace.min has 2 values, expected 3"},
        BadCase{"InfiniteNumber",
                [](auto& j) {
                  j["weights"] = {{"bbox", INFINITY}};
                },
                "weights.bbox"},
        BadCase{"MinAboveMax",
                [](auto& j) {
                  j["workspace"]["min"] = {2, 0, 0};
                },
                "workspace has min > max"},
        BadCase{"NegativeWeight",
                [](auto& j) {
                  j["weights"] = {{"occupancy", -1}};
                },
                "negative weight"},
        BadCase{"MissingMesh", [](auto& j) { j["environment"][0]["mesh"] = "nope.obj"; },
                "environment[0].mesh"},
        BadCase{"EmptyMesh", [](auto& j) { j["environment"][0]["mesh"] = "empty.obj"; },
                "environment[0].mesh"},
        BadCase{"NoMeshes", [](auto& j) { j["environment"] = nlohmann::json::array(); },
                "environment is empty"},
        BadCase{"RopeIndexOutOfRange",
                [](auto& j) { j["robot"]["grippers"][0]["rope_index"] = 25; },
                "robot.grippers[0].rope_index is 25"},
        BadCase{"OneGripper", [](auto& j) { j["robot"]["grippers"].erase(1); },
                "robot.grippers has 1 entries, expected 2"},
        BadCase{"BadColor", [](auto& j) { j["environment"][0]["color"] = "brown"; },
                "environment[0].color"},
        BadCase{"DuplicateCamera", [](auto& j) { j["cameras"].push_back(j["cameras"][0]); },
                "cameras[1].name"},
        BadCase{"CameraEyeIsTarget",
                [](auto& j) {
                  j["cameras"][0]["eye"] = {0, 0, 0};
                },
                "eye == target"},
        BadCase{"ZeroResolution",
                [](auto& j) {
                  j["sdf"] = {{"resolution", 0}};
                },
                "sdf.resolution"},
        BadCase{"RotationBeyondPi",
                [](auto& j) {
                  j["transform_bounds"] = {{"rotation_max", {4, 0, 0}}};
                },
                "beyond pi"}),
    [](const auto& test) { return std::string(test.param.name); });

TEST_F(SceneFileTest, MalformedJsonNamesFileAndLine) {
  writeText(dir_ / "scene.json", "{\"name\": \"x\",\n \"environment\": [}");
  try {
    augment::loadScene(dir_ / "scene.json");
    FAIL() << "expected core::InputError";
  } catch (const core::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("scene.json: malformed JSON"), std::string::npos) << m;
    EXPECT_NE(m.find("line 2"), std::string::npos) << m;
  }
}

TEST_F(SceneFileTest, MissingFileIsAnError) {
  EXPECT_THROW(augment::loadScene(dir_ / "absent.json"), core::InputError);
}

TEST(BundledScene, LoadsAllMeshesAndCameras) {
  const augment::Scene s = augment::loadScene(sourceDir() / "scenes/engine_bay.json");
  EXPECT_EQ(s.name, "engine_bay");
  EXPECT_GE(s.environment.size(), 6u);
  for (const auto& m : s.environment) EXPECT_GT(m.mesh.triangles.size(), 0u) << m.name;
  EXPECT_NE(s.camera("front"), nullptr);
  EXPECT_EQ(s.rope.points, 25);
  EXPECT_TRUE(fs::exists(s.robot.urdf)) << s.robot.urdf;
}

}  // namespace
