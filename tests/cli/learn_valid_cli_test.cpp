// `augscope learn-valid` and `--valid-model` end to end: the same seed gives the same model file
// for -j1 and -j2; augment/batch with --valid-model (or a scene naming a model) record it in the
// run; bad inputs exit 2 with one line on stderr and write nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "augment/augmentation_io.h"
#include "augment/valid_model.h"
#include "common/run_command.h"
#include "common/scene_copy.h"

namespace {

namespace fs = std::filesystem;
using testing_common::lineCount;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

fs::path bundledModel() {
  return sourceDir() / "scenes" / "engine_bay_valid_model.json";
}
fs::path engineBay() {
  return sourceDir() / "scenes" / "engine_bay.json";
}

TEST(LearnValidCommand, SameSeedSameBytesForAnyThreadCount) {
  const fs::path dir = testing_common::freshDir("learn_valid");
  std::vector<std::string> args = {"learn-valid", "--scene",   engineBay().string(),
                                   "--samples",   "24",        "--states",
                                   "2",           "--centers", "12",
                                   "--seed",      "5"};
  auto run = [&](const std::string& threads, const fs::path& out) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"-j", threads, "--out", out.string()});
    return runAugscope(a);
  };
  const auto r1 = run("1", dir / "j1.json");
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const auto r2 = run("2", dir / "j2.json");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(slurp(dir / "j1.json"), slurp(dir / "j2.json"));
  EXPECT_NE(r1.out.find("Spearman rho"), std::string::npos) << r1.out;
  EXPECT_NE(r1.err.find("48/48 simulations"), std::string::npos) << r1.err;
  const augment::ValidModel model = augment::loadValidModel(dir / "j1.json");
  EXPECT_EQ(model.centers().size(), 12u);
  EXPECT_EQ(model.training.at("seed").get<int>(), 5);
  EXPECT_EQ(model.training.at("states").size(), 2u);
  // Another seed draws other transforms.
  const auto r3 =
      runAugscope({"learn-valid", "--scene", engineBay().string(), "--samples", "24", "--states",
                   "1", "--centers", "12", "--seed", "6", "--out", (dir / "s6.json").string()});
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
  EXPECT_NE(slurp(dir / "s6.json"), slurp(dir / "j1.json"));
  fs::remove_all(dir);
}

TEST(LearnValidCommand, BadOptionsExit2WithOneLineAndWriteNothing) {
  const fs::path dir = testing_common::freshDir("learn_valid_bad");
  const fs::path out = dir / "model.json";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--samples", "5"}, "--samples must be at least 20, got 5"},
      {{"--states", "0"}, "--states must be at least 1, got 0"},
      {{"-j", "-1"}, "-j must be ≥ 0 (0: all cores), got -1"},
      {{"--recordings", (dir / "nowhere").string()}, "nowhere: not a folder of recordings"}};
  for (const auto& [extra, message] : cases) {
    std::vector<std::string> a = {"learn-valid", "--scene", engineBay().string(), "--out",
                                  out.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    const auto r = runAugscope(a);
    EXPECT_EQ(r.exit_code, 2) << extra[0] << ": " << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("augscope: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  fs::remove_all(dir);
}

TEST(ValidModelOption, AugmentRecordsTheModelItUsed) {
  const fs::path dir = testing_common::freshDir("valid_model_option");
  const auto r = runAugscope({"augment", testing_common::examplePath("hanging_free").string(), "-n",
                              "3", "--no-trace", "--valid-model", bundledModel().string(), "--out",
                              (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const augment::AugmentationRun run = augment::loadAugmentations(dir / "out/augmentations.json");
  EXPECT_EQ(run.settings.valid.model, bundledModel());
  // A learned cost is at least the threshold (0.1 by default): the rule's would be 0 here.
  for (const augment::AugmentationResult& a : run.augmentations)
    EXPECT_GE(a.final_costs[augment::kValidObjective].cost, run.settings.valid.threshold);

  // The same through a scene file that names the model.
  const fs::path scene = testing_common::writeSceneCopy(dir / "scene", [](nlohmann::json& s) {
    s["valid"]["model"] = bundledModel().string();
    s["valid"]["threshold"] = 0.02;
  });
  const auto b =
      runAugscope({"batch", (sourceDir() / "assets/examples").string(), "--scene", scene.string(),
                   "-n", "1", "--no-trace", "--shard", "1/9", "--out", (dir / "batch").string()});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  bool found = false;
  for (const auto& entry : fs::directory_iterator(dir / "batch")) {
    if (!fs::exists(entry.path() / "augmentations.json")) continue;
    const augment::AugmentationRun br =
        augment::loadAugmentations(entry.path() / "augmentations.json");
    EXPECT_EQ(br.settings.valid.model, bundledModel());
    EXPECT_EQ(br.settings.valid.threshold, 0.02);
    found = true;
  }
  EXPECT_TRUE(found);
  fs::remove_all(dir);
}

TEST(ValidModelOption, BadModelFilesExit2WithOneLineNamingTheFile) {
  const fs::path dir = testing_common::freshDir("valid_model_bad");
  nlohmann::json j = nlohmann::json::parse(slurp(bundledModel()));
  j["input_size"] = 4;
  std::ofstream(dir / "four.json") << j.dump();
  std::ofstream(dir / "broken.json") << "[1, 2";
  for (const std::string name : {"absent.json", "four.json", "broken.json"}) {
    const auto r =
        runAugscope({"augment", testing_common::examplePath("hanging_free").string(), "-n", "1",
                     "--valid-model", (dir / name).string(), "--out", (dir / "out").string()});
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
  // A scene that names a missing model fails when it is loaded, naming the model file.
  const fs::path scene = testing_common::writeSceneCopy(
      dir / "scene", [](nlohmann::json& s) { s["valid"]["model"] = "no_such_model.json"; });
  const auto r = runAugscope({"augment", testing_common::examplePath("hanging_free").string(), "-n",
                              "1", "--scene", scene.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("no_such_model.json: validity model file not found"), std::string::npos)
      << r.err;
  fs::remove_all(dir);
}

}  // namespace
