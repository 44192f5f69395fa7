// The bundled recordings (assets/examples/*.json) checked by their numbers against the engine-bay
// scene, its SDF and its robot; and the recording-script machinery that makes them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <unistd.h>

#include "augment/example.h"
#include "augment/recording_script.h"
#include "augment/robot.h"
#include "augment/rope_sim.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "common/bundled_bay.h"
#include "core/input_error.h"

namespace augment {
namespace {

namespace fs = std::filesystem;

using testing_common::sourceDir;

std::vector<fs::path> jsonFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The scene, its SDF, robot and exact geometry, loaded once for all tests.
using Bay = testing_common::BundledBay;
using testing_common::bundledBay;

fs::path examplesDir() {
  return sourceDir() / "assets" / "examples";
}

// Joints of a state in the robot's order (the recording stores them by name).
std::vector<double> robotJoints(const Example& example, const State& state,
                                const RobotModel& robot) {
  std::vector<double> joints(robot.jointCount(), 0.0);
  for (size_t j = 0; j < example.joint_names.size(); ++j) {
    const int index = robot.jointIndex(example.joint_names[j]);
    EXPECT_GE(index, 0) << example.name << ": unknown joint " << example.joint_names[j];
    if (index >= 0) joints[index] = state.joints[j];
  }
  return joints;
}

class Recording : public ::testing::TestWithParam<fs::path> {};

TEST_P(Recording, IsPhysicallyConsistent) {
  const Bay& b = bundledBay();
  const Example example = loadExample(GetParam(), b.scene.rope.points);
  const std::array<int, 2> held = heldIndices(b.scene);
  const double rest = b.scene.rope.length / (b.scene.rope.points - 1);
  const double radius = b.scene.rope.radius;

  ASSERT_GE(example.states.size(), 3u);
  ASSERT_LE(example.states.size(), 5u);
  ASSERT_EQ(example.actions.size(), example.states.size() - 1);
  ASSERT_EQ(example.joint_names.size(), static_cast<size_t>(b.robot->jointCount()));

  double min_sdf = 1e9, max_strain = 0;
  for (size_t s = 0; s < example.states.size(); ++s) {
    const State& state = example.states[s];
    SCOPED_TRACE(example.name + " state " + std::to_string(s));
    for (size_t i = 0; i + 1 < state.rope.size(); ++i) {
      const double strain = std::abs((state.rope[i + 1] - state.rope[i]).norm() / rest - 1);
      max_strain = std::max(max_strain, strain);
      EXPECT_LT(strain, 0.05) << "segment " << i;
    }
    for (size_t i = 0; i < state.rope.size(); ++i) {
      const double d = b.sdf.value(state.rope[i]);
      min_sdf = std::min(min_sdf, d);
      // The issue's reading: no rope point (centre) deeper than 5 mm inside the environment.
      EXPECT_GT(d, -0.005) << "point " << i;
      // The strict reading, relative to the rope's surface: SDF >= radius - 5 mm.
      EXPECT_GE(d, radius - 0.005) << "point " << i;
    }
    // The grippers hold the rope's ends...
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT((state.grippers[k] - state.rope[held[k]]).norm(), 1e-9) << "gripper " << k;
    }
    // ...and the recorded joints put the tool links there.
    const std::vector<double> joints = robotJoints(example, state, *b.robot);
    EXPECT_TRUE(b.robot->withinLimits(joints));
    const std::array<Eigen::Vector3d, 2> tools = b.robot->toolPositions(joints);
    for (int k = 0; k < 2; ++k) {
      // RecordingLimits::ik_tolerance (0.5 mm), plus rounding.
      EXPECT_LT((tools[k] - state.grippers[k]).norm(), RecordingLimits{}.ik_tolerance + 1e-6)
          << "tool " << k;
    }
    // Actions are the commanded positions, which the pinned rope ends reach exactly.
    if (s > 0) {
      for (int k = 0; k < 2; ++k) {
        EXPECT_LT((example.actions[s - 1].grippers[k] - state.grippers[k]).norm(), 1e-9);
      }
    }
  }
  RecordProperty("min_sdf", std::to_string(min_sdf));
  RecordProperty("min_sdf_minus_radius", std::to_string(min_sdf - radius));
  RecordProperty("max_strain", std::to_string(max_strain));
  std::printf("%s: min SDF %.4f m (surface %+.4f m), max strain %.4f\n", example.name.c_str(),
              min_sdf, min_sdf - radius, max_strain);
  ASSERT_TRUE(example.label.is_object());
  EXPECT_TRUE(example.label.contains("category"));
}

// Re-running the recording's script reproduces it: the committed files are up to date with the
// scripts, the simulator and the SDF.
TEST_P(Recording, IsReproducedByItsScript) {
  const Bay& b = bundledBay();
  const Example recorded = loadExample(GetParam(), b.scene.rope.points);
  ASSERT_TRUE(recorded.label.contains("script"));
  const fs::path script_file =
      examplesDir() / "scripts" / recorded.label["script"].get<std::string>();
  RecordingScript script = loadRecordingScript(script_file);
  script.seed = recorded.label["seed"].get<std::uint64_t>();
  const Example again =
      simulateRecording(script, b.scene, b.sdf, *b.robot, ropeSimSettings(b.scene),
                        recorded.scene.string(), RecordingLimits{}, nullptr, b.collision.get());
  ASSERT_EQ(again.states.size(), recorded.states.size());
  for (size_t s = 0; s < again.states.size(); ++s) {
    for (size_t i = 0; i < again.states[s].rope.size(); ++i) {
      // Same build, same inputs: identical up to JSON round trip (exact) - allow 1 um for a
      // different compiler's floating-point contraction.
      EXPECT_LT((again.states[s].rope[i] - recorded.states[s].rope[i]).norm(), 1e-6)
          << recorded.name << " state " << s << " point " << i
          << ": regenerate with scripts/regenerate_assets.sh";
    }
    ASSERT_EQ(again.states[s].joints.size(), recorded.states[s].joints.size());
    for (size_t j = 0; j < again.joint_names.size(); ++j) {
      // The recording stores joints by name; compare by name.
      const auto it =
          std::find(recorded.joint_names.begin(), recorded.joint_names.end(), again.joint_names[j]);
      ASSERT_NE(it, recorded.joint_names.end()) << again.joint_names[j];
      const double recorded_value = recorded.states[s].joints[it - recorded.joint_names.begin()];
      EXPECT_NEAR(again.states[s].joints[j], recorded_value, 1e-6)
          << recorded.name << " state " << s << " joint " << again.joint_names[j]
          << ": regenerate with scripts/regenerate_assets.sh (did the robot change?)";
    }
  }
}

std::vector<fs::path> recordings() {
  return jsonFiles(examplesDir());
}

INSTANTIATE_TEST_SUITE_P(Bundled, Recording, ::testing::ValuesIn(recordings()),
                         [](const ::testing::TestParamInfo<fs::path>& test) {
                           std::string name = test.param.stem().string();
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(Recordings, CoverTheRequiredCategories) {
  const std::vector<fs::path> files = recordings();
  EXPECT_GE(files.size(), 8u);
  std::map<std::string, int> categories;
  for (const fs::path& file : files) {
    const Example example = loadExample(file);
    ASSERT_TRUE(example.label.contains("category")) << file;
    ++categories[example.label["category"].get<std::string>()];
  }
  for (const char* required : {"draped", "hanging", "under_engine", "snagged", "on_platform"}) {
    EXPECT_GE(categories[required], 1) << "no recording of category " << required;
  }
}

// The categories are what they claim, measured: draped and snagged ropes touch the environment,
// hanging ones do not, under_engine ropes have points under the engine body.
TEST(Recordings, CategoriesMatchTheirContacts) {
  const Bay& b = bundledBay();
  const double radius = b.scene.rope.radius;
  const double margin = b.scene.occupancy.contact_margin;
  for (const fs::path& file : recordings()) {
    const Example example = loadExample(file);
    const std::string category = example.label["category"].get<std::string>();
    for (size_t s = 0; s < example.states.size(); ++s) {
      const RopeStats stats = ropeStats(b.sdf, example.states[s].rope, 1, radius, margin);
      SCOPED_TRACE(example.name + " state " + std::to_string(s));
      if (category == "hanging") {
        EXPECT_EQ(stats.contacts, 0);
      }
      if (category == "draped" || category == "snagged" || category == "on_platform") {
        EXPECT_GE(stats.contacts, 3);
      }
      if (category == "on_platform") {
        int on_floor = 0;
        for (const Eigen::Vector3d& p : example.states[s].rope) on_floor += p.z() < radius + 0.005;
        EXPECT_GE(on_floor, 8);
      }
      if (category == "under_engine") {
        // Points below the body's underside (z < 6 cm) and inside its footprint (the engine is
        // yawed 0.2 rad about (0, 0.75)); near contact: the tunnel is 6 cm high.
        int under = 0;
        for (const Eigen::Vector3d& p : example.states[s].rope) {
          const Eigen::Vector2d q = Eigen::Rotation2Dd(-0.2) * Eigen::Vector2d(p.x(), p.y() - 0.75);
          under += p.z() < 0.06 && std::abs(q.x()) < 0.145 && std::abs(q.y()) < 0.115;
        }
        EXPECT_GE(under, 3);
        EXPECT_LT(stats.min_sdf, radius + 0.03);
      }
    }
  }
}

TEST(Recordings, EveryScriptHasItsRecording) {
  std::set<std::string> names;
  for (const fs::path& file : recordings()) names.insert(file.stem().string());
  const std::vector<fs::path> scripts = jsonFiles(examplesDir() / "scripts");
  EXPECT_EQ(scripts.size(), names.size());
  for (const fs::path& file : scripts) {
    const std::string name = loadRecordingScript(file).name;
    EXPECT_TRUE(names.count(name)) << file;
    // scripts/regenerate_assets.sh relies on NAME.json for both.
    EXPECT_EQ(file.stem().string(), name);
  }
}

TEST(RecordingScript, PolylineIsResampledEquallyFromItsStart) {
  // An L of 0.5 + 0.5 m: the rope's 0.8 m end 0.3 m along the second leg.
  const Points rope = ropeFromPolyline({{0, 0, 0}, {0.5, 0, 0}, {0.5, 0.5, 0}}, 25, 0.8);
  ASSERT_EQ(rope.size(), 25u);
  EXPECT_LT((rope.front() - Eigen::Vector3d(0, 0, 0)).norm(), 1e-12);
  EXPECT_LT((rope.back() - Eigen::Vector3d(0.5, 0.3, 0)).norm(), 1e-12);
  // Equal spacing along the path: 1/30 m; point 15 is exactly at the corner.
  EXPECT_LT((rope[15] - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);
  EXPECT_LT((rope[6] - Eigen::Vector3d(0.2, 0, 0)).norm(), 1e-12);
  EXPECT_LT((rope[18] - Eigen::Vector3d(0.5, 0.1, 0)).norm(), 1e-12);
}

TEST(RecordingScript, ShortPolylineIsExtendedAlongItsLastSegment) {
  const Points rope = ropeFromPolyline({{0, 0, 1}, {0, 0, 0.6}}, 25, 0.8);
  EXPECT_LT((rope.back() - Eigen::Vector3d(0, 0, 0.2)).norm(), 1e-12);
  EXPECT_LT((rope[12] - Eigen::Vector3d(0, 0, 0.6)).norm(), 1e-12);
  EXPECT_THROW(ropeFromPolyline({{0, 0, 1}}, 25, 0.8), core::InputError);
}

TEST(RecordingScript, JitterIsDeterministicAndBounded) {
  RecordingScript script;
  script.via = {{0, 0, 0}, {0.5, 0, 0}};
  Action action;
  action.grippers = {Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0.4, 0, 0.3)};
  script.waypoints = {action};
  script.seed = 11;
  script.jitter = 0.01;
  const RecordingScript a = jittered(script), b = jittered(script);
  script.seed = 12;
  const RecordingScript c = jittered(script);
  double moved = 0;
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.via[i], b.via[i]);
    EXPECT_NE(a.via[i], c.via[i]);
    EXPECT_LE((a.via[i] - script.via[i]).cwiseAbs().maxCoeff(), 0.01);
    moved += (a.via[i] - script.via[i]).norm();
  }
  EXPECT_GT(moved, 1e-4);
  script.jitter = 0;
  EXPECT_EQ(jittered(script).via[1], script.via[1]);
}

class ScriptFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("augscope_script_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // The error message of loading `text` as a script ("" when it loads).
  std::string errorOf(const std::string& text) {
    const fs::path file = dir_ / "bad_script.json";
    std::ofstream(file) << text;
    try {
      loadRecordingScript(file);
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(ScriptFile, BadInputIsNamed) {
  const std::string waypoints = R"("waypoints": [{"left": [0, 0, 1], "right": [0.3, 0, 1]}])";
  EXPECT_EQ(
      errorOf(R"({"name": "a", "category": "c", "rope": [[0,0,1],[0.5,0,1]], )" + waypoints + "}"),
      "");
  EXPECT_NE(errorOf(R"({"name": "a", "category": "c", "rope": [[0,0,1]], )" + waypoints + "}")
                .find("bad_script.json: rope has 1 via points"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"name": "a", "category": "c", "colour": 1, "rope": [[0,0,1],[1,0,1]], )" +
                    waypoints + "}")
                .find("colour"),
            std::string::npos);
  EXPECT_NE(
      errorOf(R"({"name": "a b", "category": "c", "rope": [[0,0,1],[1,0,1]], )" + waypoints + "}")
          .find("name"),
      std::string::npos);
  EXPECT_NE(errorOf(R"({"name": "a", "category": "c", "rope": [[0,0,1],[1,0,1]],
                        "waypoints": [{"left": [0, 0, 1]}]})")
                .find("waypoints[0]"),
            std::string::npos);
  EXPECT_NE(
      errorOf(R"({"name": "a", "category": "c", "rope": [[0,0,1],[0,0,1]], )" + waypoints + "}")
          .find("rope[1] repeats"),
      std::string::npos);
}

TEST(RecordingScript, UnreachableWaypointRejectsTheScriptByName) {
  const Bay& b = bundledBay();
  RecordingScript script;
  script.file = "far_away.json";
  script.name = "far_away";
  script.category = "hanging";
  script.via = {{-0.2, 0.4, 0.7}, {0.0, 0.4, 0.45}, {0.2, 0.4, 0.7}};
  Action action;
  action.grippers = {Eigen::Vector3d(-0.2, 3.0, 0.7), Eigen::Vector3d(0.2, 3.0, 0.7)};
  script.waypoints = {action};
  try {
    simulateRecording(script, b.scene, b.sdf, *b.robot, ropeSimSettings(b.scene), "scene.json");
    FAIL() << "expected a core::InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("far_away.json: state 1: IK failed"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace augment
