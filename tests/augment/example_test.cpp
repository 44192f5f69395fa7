// Recordings: exact round trips, PCD ropes through the guarded reader, and every bad input.
#include "augment/example.h"

#include <gtest/gtest.h>

#include <fstream>

#include <functional>

#include "augment/json_reader.h"
#include "augment/pcd_reader.h"
#include "core/input_error.h"

namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

nlohmann::json ropeJson(double z, int n = 25) {
  nlohmann::json rope = nlohmann::json::array();
  // Values with long decimal expansions, to exercise exact round trips.
  for (int i = 0; i < n; ++i)
    rope.push_back({-0.4 + 0.8 * i / 24.0, 0.7 + 1.0 / 3.0, z + 1e-17 * i});
  return rope;
}

nlohmann::json stateJson(double z) {
  return {{"rope", ropeJson(z)},
          {"grippers", {{-0.4, 1.0 / 3.0 + 0.7, z}, {0.4, 0.7 + 1.0 / 3.0, z}}},
          {"joints", {{"left_joint_1", 0.1}, {"right_joint_1", -0.2 / 3.0}}}};
}

class ExampleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("augscope_example_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    example_ = {{"name", "test_example"},
                {"scene", "../scenes/engine_bay.json"},
                {"states", {stateJson(0.3), stateJson(0.25)}},
                {"actions", {{{"grippers", {{-0.35, 0.8, 0.25}, {0.35, 0.8, 0.25}}}}}},
                {"label", {{"is_close", true}}}};
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string loadError(int expected_points = 25) {
    writeText(dir_ / "ex.json", example_.dump());
    try {
      augment::loadExample(dir_ / "ex.json", expected_points);
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  nlohmann::json example_;
};

TEST_F(ExampleTest, RoundTripIsExact) {
  writeText(dir_ / "ex.json", example_.dump());
  const augment::Example a = augment::loadExample(dir_ / "ex.json");
  ASSERT_EQ(a.states.size(), 2u);
  EXPECT_EQ(a.states[0].rope.size(), 25u);
  EXPECT_EQ(a.joint_names, (std::vector<std::string>{"left_joint_1", "right_joint_1"}));
  EXPECT_EQ(a.label["is_close"], true);
  augment::saveExample(a, dir_ / "copy.json");
  const augment::Example b = augment::loadExample(dir_ / "copy.json");
  for (size_t s = 0; s < a.states.size(); ++s) {
    for (size_t i = 0; i < a.states[s].rope.size(); ++i) {
      // Bit-exact, not approximately equal.
      EXPECT_EQ(a.states[s].rope[i], b.states[s].rope[i]);
    }
    EXPECT_EQ(a.states[s].grippers[0], b.states[s].grippers[0]);
    EXPECT_EQ(a.states[s].joints, b.states[s].joints);
  }
  EXPECT_EQ(a.actions[0].grippers[1], b.actions[0].grippers[1]);
  EXPECT_EQ(augment::exampleToJson(a).dump(), augment::exampleToJson(b).dump());
  EXPECT_EQ(augment::scenePathOf(b, dir_ / "copy.json"),
            (dir_ / "../scenes/engine_bay.json").lexically_normal());
}

TEST_F(ExampleTest, RopeFromAsciiPcd) {
  std::string pcd =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 25\n"
      "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 25\nDATA ascii\n";
  for (int i = 0; i < 25; ++i) pcd += std::to_string(0.01 * i) + " 0.5 0.25\n";
  writeText(dir_ / "rope.pcd", pcd);
  example_["states"][1]["rope"] = "rope.pcd";
  writeText(dir_ / "ex.json", example_.dump());
  const augment::Example a = augment::loadExample(dir_ / "ex.json");
  EXPECT_NEAR(a.states[1].rope[24].x(), 0.24, 1e-6);
  EXPECT_NEAR(a.states[1].rope[3].z(), 0.25, 1e-7);
}

struct PcdCase {
  const char* name;
  const char* contents;
  const char* expected;
};

class BadPcdTest : public ExampleTest, public ::testing::WithParamInterface<PcdCase> {};

TEST_P(BadPcdTest, IsRejectedWithoutCrashing) {
  writeText(dir_ / "rope.pcd", GetParam().contents);
  example_["states"][0]["rope"] = "rope.pcd";
  const std::string m = loadError();
  EXPECT_NE(m.find("ex.json: states[0].rope"), std::string::npos) << m;
  EXPECT_NE(m.find(GetParam().expected), std::string::npos) << m;
}

#define PCD_HEADER(n)                                                         \
  "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " #n \
  "\nHEIGHT 1\n"                                                              \
  "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " #n "\n"

INSTANTIATE_TEST_SUITE_P(
    AllCases, BadPcdTest,
    ::testing::Values(
        PcdCase{"Empty", "", "empty"},
        PcdCase{"Garbage",
                "\x7f"
                "ELF garbage\x01\x02",
                "PCD file lacks x, y, z fields"},
        PcdCase{"NoFields", "VERSION 0.7\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "PCD"},
        PcdCase{"WrongCount", PCD_HEADER(2) "DATA ascii\n1 2 3\n4 5 6\n",
                "has 2 points, expected 25"},
        PcdCase{"NonNumeric", PCD_HEADER(25) "DATA ascii\n1 2 abc\n", "\"abc\" is not a number"},
        PcdCase{"Truncated", PCD_HEADER(25) "DATA ascii\n1 2 3\n", "has 1 data lines"},
        PcdCase{"TruncatedBinary", PCD_HEADER(25) "DATA binary\n\x01\x02", "truncated"}),
    [](const auto& test) { return std::string(test.param.name); });

struct BadCase {
  const char* name;
  std::function<void(nlohmann::json&)> mutate;
  const char* expected;
};

class BadExampleTest : public ExampleTest, public ::testing::WithParamInterface<BadCase> {};

TEST_P(BadExampleTest, GivesOneLineError) {
  GetParam().mutate(example_);
  const std::string m = loadError();
  EXPECT_NE(m.find("ex.json: "), std::string::npos) << m;
  EXPECT_NE(m.find(GetParam().expected), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

INSTANTIATE_TEST_SUITE_P(
    AllCases, BadExampleTest,
    ::testing::Values(
        BadCase{"SingleState",
                [](auto& j) {
                  j["states"].erase(1);
                  j["actions"] = nlohmann::json::array();
                },
                "states has 1 states, expected at least 2"},
        BadCase{"WrongPointCount", [](auto& j) { j["states"][1]["rope"] = ropeJson(0.2, 24); },
                "states[1].rope has 24 points, expected 25"},
        BadCase{"NaN", [](auto& j) { j["states"][0]["rope"][3][1] = NAN; },
                "states[0].rope[3][1] is null, expected a number"},
        BadCase{"MissingActions", [](auto& j) { j.erase("actions"); }, "actions is missing"},
        BadCase{"TooManyActions", [](auto& j) { j["actions"].push_back(j["actions"][0]); },
                "actions has 2 entries, expected 1"},
        BadCase{"OneGripper", [](auto& j) { j["states"][0]["grippers"].erase(1); },
                "states[0].grippers has 1 entries"},
        BadCase{"JointMismatch", [](auto& j) { j["states"][1]["joints"]["elbow"] = 0.0; },
                "states[1].joints.elbow is not a joint of states[0]"},
        BadCase{"JointsNotObject",
                [](auto& j) {
                  j["states"][0]["joints"] = {1, 2};
                },
                "states[0].joints is array"},
        BadCase{"UnknownKey", [](auto& j) { j["stats"] = 1; }, "stats is an unknown key"},
        BadCase{"WrongFormat", [](auto& j) { j["format"] = "other"; }, "format is \"other\""},
        BadCase{"MissingPcd", [](auto& j) { j["states"][0]["rope"] = "nope.pcd"; },
                "PCD file not found"}),
    [](const auto& test) { return std::string(test.param.name); });

TEST_F(ExampleTest, UnknownJointNameAgainstRobot) {
  writeText(dir_ / "ex.json", example_.dump());
  const augment::Example a = augment::loadExample(dir_ / "ex.json");
  EXPECT_NO_THROW(augment::checkJointNames(a, {"right_joint_1", "left_joint_1"}, dir_ / "ex.json"));
  try {
    augment::checkJointNames(a, {"left_joint_1", "right_joint_2"}, dir_ / "ex.json");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("right_joint_1 is not a joint of the robot"),
              std::string::npos)
        << e.what();
  }
}

TEST(WriteFileAtomically, LeavesNoTemporaryAndReplacesContents) {
  const fs::path dir =
      fs::temp_directory_path() / ("augscope_atomic_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  augment::writeFileAtomically(dir / "a.txt", "first");
  augment::writeFileAtomically(dir / "a.txt", "second");
  std::ifstream in(dir / "a.txt");
  std::string s;
  std::getline(in, s);
  EXPECT_EQ(s, "second");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THROW(augment::writeFileAtomically(dir / "no/such/dir/a.txt", "x"), core::InputError);
  fs::remove_all(dir);
}

}  // namespace
