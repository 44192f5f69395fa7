// `augscope augment` and `augscope batch` end to end on the bundled recordings: the outputs exist,
// parse and load as recordings; identical seeds give identical files, for any -j; each bad input
// exits non-zero with one line on stderr and writes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::lineCount;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

// The document without its "timing" (the only part that may differ between identical runs).
nlohmann::json withoutTiming(const fs::path& file) {
  nlohmann::json j = nlohmann::json::parse(slurp(file));
  j.erase("timing");
  return j;
}

TEST(AugmentCommand, WritesAugmentationsRecordingsAndTrace) {
  const fs::path dir = testing_common::freshDir("augment") / "out";
  const auto r = runAugscope({"augment", testing_common::examplePath("draped_engine").string(),
                              "-n", "6", "--seed", "1", "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("augmentations/s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("accepted"), std::string::npos) << r.out;

  const augment::AugmentationRun run = augment::loadAugmentations(dir / "augmentations.json");
  ASSERT_EQ(run.augmentations.size(), 6u);
  EXPECT_EQ(run.example_name, "draped_engine");
  EXPECT_EQ(run.settings.augment.seed, 1u);
  EXPECT_EQ(run.layout.states, 4);
  size_t steps = 0;
  for (const augment::AugmentationResult& a : run.augmentations) {
    steps += a.trace.steps.size();
    EXPECT_FALSE(a.trace.steps.empty());
    EXPECT_EQ(a.reasons.empty(), a.accepted());
    const fs::path recording = dir / augment::recordingFileName(a.index);
    ASSERT_EQ(fs::exists(recording), a.accepted()) << recording;
    if (!a.accepted()) continue;
    // Loadable as a recording whose scene resolves from DIR.
    const augment::Example ex = augment::loadExample(recording);
    EXPECT_EQ(ex.name, "draped_engine_aug_" + std::string(a.index < 10 ? "00" : "0") +
                           std::to_string(a.index));
    EXPECT_TRUE(fs::exists(augment::scenePathOf(ex, recording)))
        << augment::scenePathOf(ex, recording);
    EXPECT_EQ(ex.states.size(), 4u);
    EXPECT_EQ(ex.states[0].rope[3], a.augmented.states[0].rope[3]);
  }
  // trace.csv: a header and one row per step.
  EXPECT_EQ(lineCount(slurp(dir / "trace.csv")), static_cast<int>(steps) + 1);
  fs::remove_all(dir.parent_path());
}

TEST(AugmentCommand, IdenticalSeedsGiveIdenticalFiles) {
  const fs::path root = testing_common::freshDir("augment_seed");
  for (const char* out : {"a", "b"}) {
    const auto r = runAugscope({"augment", testing_common::examplePath("hanging_free").string(),
                                "-n", "4", "--seed", "9", "--out", (root / out).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(withoutTiming(root / "a/augmentations.json"),
            withoutTiming(root / "b/augmentations.json"));
  EXPECT_EQ(slurp(root / "a/trace.csv"), slurp(root / "b/trace.csv"));
  const auto r = runAugscope({"augment", testing_common::examplePath("hanging_free").string(), "-n",
                              "4", "--seed", "10", "--out", (root / "c").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(withoutTiming(root / "a/augmentations.json")["augmentations"][0]["target"],
            withoutTiming(root / "c/augmentations.json")["augmentations"][0]["target"]);
  fs::remove_all(root);
}

TEST(AugmentCommand, GaussianBaselineIsCheckedAndReported) {
  const fs::path dir = testing_common::freshDir("augment_gauss") / "out";
  const auto r = runAugscope({"augment", testing_common::examplePath("on_platform").string(), "-n",
                              "3", "--method", "gaussian", "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const augment::AugmentationRun run = augment::loadAugmentations(dir / "augmentations.json");
  ASSERT_EQ(run.augmentations.size(), 3u);
  for (const augment::AugmentationResult& a : run.augmentations) {
    EXPECT_EQ(a.method, augment::Method::kGaussian);
    EXPECT_NE(a.status, augment::AugmentationStatus::kNotRun);
    // σ = 3 cm per coordinate moves the tools off the rope ends far beyond 5 mm.
    EXPECT_GT(a.check.max_ik_error, run.settings.acceptance.max_ik_error);
    EXPECT_FALSE(a.accepted());
  }
  fs::remove_all(dir.parent_path());
}

// Was flaky (-j1 vs -j2 differed in IK robot costs): the threads shared the robot's KDL chains,
// whose joints memoize their last pose in mutable members.
// RobotTest.ConcurrentIkGivesTheSerialResults tests that cause directly.
TEST(BatchCommand, ResultsAreIdenticalForAnyThreadCount) {
  const fs::path root = testing_common::freshDir("batch");
  const fs::path examples = sourceDir() / "assets/examples";
  for (const char* j : {"1", "2"}) {
    const auto r = runAugscope({"batch", examples.string(), "-n", "2", "--seed", "5", "--no-trace",
                                "-j", j, "--out", (root / j).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("augmentations"), std::string::npos) << "progress bar on stderr";
  }
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(examples)) {
    if (entry.path().extension() != ".json") continue;
    const std::string name = augment::loadExample(entry.path()).name;
    const fs::path a = root / "1" / name / "augmentations.json",
                   b = root / "2" / name / "augmentations.json";
    ASSERT_TRUE(fs::exists(a)) << a;
    EXPECT_EQ(withoutTiming(a), withoutTiming(b)) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 9);
  fs::remove_all(root);
}

struct BadInput {
  std::string name;
  std::vector<std::string> args;  // OUT is replaced by the output folder
  std::string message;            // expected in the one-line error
};

class AugmentBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(AugmentBadInput, ExitsTwoWithOneLineAndWritesNothing) {
  const fs::path root = testing_common::freshDir("augment_bad");
  // A scene that expects 30 rope points, with absolute mesh and robot paths.
  std::string scene = slurp(sourceDir() / "scenes/engine_bay.json");
  scene = std::regex_replace(scene, std::regex("\\.\\./assets/"),
                             (sourceDir() / "assets").string() + "/");
  // Robots whose wrist mesh is missing or has a hole (not watertight: inside tests would lie).
  for (const std::string kind : {"missing", "open"}) {
    const fs::path robot = root / ("robot_" + kind);
    fs::copy(sourceDir() / "assets/robot", robot, fs::copy_options::recursive);
    std::ofstream(root / ("scene_" + kind + ".json")) << std::regex_replace(
        scene, std::regex((sourceDir() / "assets/robot/").string()), robot.string() + "/");
  }
  fs::remove(root / "robot_missing/wrist.obj");
  std::string wrist = slurp(root / "robot_open/wrist.obj");
  wrist.erase(wrist.rfind("\nf "));  // the last face
  std::ofstream(root / "robot_open/wrist.obj") << wrist << "\n";
  scene = std::regex_replace(scene, std::regex("\"points\": 25"), "\"points\": 30");
  std::ofstream(root / "scene30.json") << scene;
  std::ofstream(root / "broken.json") << "{\"format\": ";
  // Recordings that parse but do not fit the scene: a finite but absurd rope point, a stretched
  // segment, a joint outside its URDF limits.
  const auto recording = [&](const std::string& name, auto change) {
    nlohmann::json r =
        nlohmann::json::parse(slurp(sourceDir() / "assets/examples/hanging_free.json"));
    r["scene"] = (sourceDir() / "scenes/engine_bay.json").string();
    change(r);
    std::ofstream(root / name) << r.dump();
  };
  recording("far.json", [](nlohmann::json& r) { r["states"][1]["rope"][3][0] = 1e308; });
  recording("stretched.json", [](nlohmann::json& r) {
    r["states"][0]["rope"][12][2] = r["states"][0]["rope"][12][2].get<double>() + 0.05;
  });
  recording("joint.json",
            [](nlohmann::json& r) { r["states"][2]["joints"]["right_joint_4"] = 99.0; });
  const fs::path out = root / "out";
  std::vector<std::string> args;
  for (std::string a : GetParam().args) {
    a = std::regex_replace(a, std::regex("OUT"), out.string());
    a = std::regex_replace(a, std::regex("ROOT"), root.string());
    a = std::regex_replace(a, std::regex("EXAMPLES"), (sourceDir() / "assets/examples").string());
    args.push_back(a);
  }
  const auto r = runAugscope(args);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing written";
  fs::remove_all(root);
}

INSTANTIATE_TEST_SUITE_P(
    EachBadInput, AugmentBadInput,
    ::testing::Values(
        BadInput{"MissingExample", {"augment", "ROOT/nope.json", "--out", "OUT"}, "nope.json"},
        BadInput{
            "MalformedExample", {"augment", "ROOT/broken.json", "--out", "OUT"}, "broken.json"},
        BadInput{
            "MissingScene",
            {"augment", "EXAMPLES/hanging_free.json", "--scene", "ROOT/none.json", "--out", "OUT"},
            "none.json"},
        BadInput{"RobotMeshMissing",
                 {"augment", "EXAMPLES/hanging_free.json", "--scene", "ROOT/scene_missing.json",
                  "--out", "OUT"},
                 "wrist.obj"},
        BadInput{"RobotMeshNotWatertight",
                 {"augment", "EXAMPLES/hanging_free.json", "--scene", "ROOT/scene_open.json",
                  "--out", "OUT"},
                 "not watertight"},
        BadInput{"WrongScene",
                 {"augment", "EXAMPLES/hanging_free.json", "--scene", "ROOT/scene30.json", "--out",
                  "OUT"},
                 "expected 30"},
        BadInput{"RopePointFarOutside",
                 {"augment", "ROOT/far.json", "--out", "OUT"},
                 "far.json: states[1].rope[3] (1e+308, "},
        BadInput{"StretchedRopeSegment",
                 {"augment", "ROOT/stretched.json", "--out", "OUT"},
                 "stretched.json: states[0].rope segment 11-12 is 0.0"},
        BadInput{"JointOutsideItsLimits",
                 {"augment", "ROOT/joint.json", "--out", "OUT"},
                 "joint.json: states[2].joints.right_joint_4 is 99 rad, outside its URDF limits"},
        BadInput{"ZeroCount",
                 {"augment", "EXAMPLES/hanging_free.json", "-n", "0", "--out", "OUT"},
                 "-n must be at least 1, got 0"},
        BadInput{"NegativeCount",
                 {"augment", "EXAMPLES/hanging_free.json", "-n", "-3", "--out", "OUT"},
                 "-n must be at least 1, got -3"},
        BadInput{"ZeroAttempts",
                 {"augment", "EXAMPLES/hanging_free.json", "--attempts", "0", "--out", "OUT"},
                 "--attempts must be at least 1"},
        BadInput{"UnknownMethod",
                 {"augment", "EXAMPLES/hanging_free.json", "--method", "magic", "--out", "OUT"},
                 "--method is 'magic'"},
        BadInput{"BatchOfMissingFolder", {"batch", "ROOT/none", "--out", "OUT"}, "none"},
        BadInput{"BatchWithABadRecording", {"batch", "ROOT", "--out", "OUT"}, "broken.json"},
        BadInput{"BatchNegativeThreads", {"batch", "EXAMPLES", "-j", "-1", "--out", "OUT"}, "-j"}),
    [](const ::testing::TestParamInfo<BadInput>& test) { return test.param.name; });

}  // namespace
