// `augscope benefit`: the --quick run CI makes gives the same numbers for the same seed whatever
// the thread count, writes every file it names, and bad input is refused.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/expect_refused.h"
#include "common/run_command.h"
#include "common/scene_copy.h"
#include "common/test_scale.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;

std::vector<std::string> quickArgs(const fs::path& out, const std::string& threads) {
  std::vector<std::string> args{"benefit",
                                "--scene",
                                (testing_common::sourceDir() / "scenes/engine_bay.json").string(),
                                "--quick",
                                "-j",
                                threads,
                                "--cache",
                                testing_common::testCacheDir(),
                                "--out",
                                out.string()};
  if (testing_common::kSanitizedBuild)  // the same code paths, smaller
    args.insert(args.end(), {"--originals", "4,8", "--pool", "8", "--test", "20", "--seeds", "2",
                             "--augmentations", "1", "--steps", "100"});
  return args;
}

TEST(BenefitCommand, QuickRunIsTheSameForAnyThreadCount) {
  const fs::path dir = testing_common::freshDir("benefit_quick");
  const auto one = runAugscope(quickArgs(dir / "j1", "1"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto two = runAugscope(quickArgs(dir / "j2", "2"));
  ASSERT_EQ(two.exit_code, 0) << two.err;
  for (const char* file : {"benefit.csv", "table.md"})
    EXPECT_EQ(testing_common::slurp(dir / "j1" / file), testing_common::slurp(dir / "j2" / file))
        << file;
  nlohmann::json a = nlohmann::json::parse(testing_common::slurp(dir / "j1/benefit.json"));
  nlohmann::json b = nlohmann::json::parse(testing_common::slurp(dir / "j2/benefit.json"));
  a.erase("seconds");
  b.erase("seconds");
  for (auto* j : {&a, &b})
    for (auto& m : (*j)["augmentation"]) m.erase("worker_seconds");
  EXPECT_EQ(a, b);

  // What the table promises: every method at every N, intervals around their means, the Gaussian
  // baseline's kept labels checked, the test set of the size asked for (one draw may fail).
  const int sizes = 2, methods = 4;
  ASSERT_EQ(a["results"].size(), size_t(sizes * methods));
  for (const auto& cell : a["results"]) {
    for (const char* metric : {"accuracy", "balanced_accuracy", "auc"}) {
      const auto& i = cell[metric];
      EXPECT_LE(i["lo"].get<double>(), i["mean"].get<double>()) << cell;
      EXPECT_GE(i["hi"].get<double>(), i["mean"].get<double>()) << cell;
      // Better than chance on this task (not with the sanitizer build's handful of examples).
      if (!testing_common::kSanitizedBuild) {
        EXPECT_GT(i["mean"].get<double>(), 0.5) << cell;
      }
    }
    EXPECT_EQ(cell["per_seed"].size(), a["seeds"].get<size_t>());
  }
  EXPECT_GE(a["test"]["transitions"].get<int>(), testing_common::kSanitizedBuild ? 18 : 290);
  for (const auto& m : a["augmentation"])
    if (m["method"] != "none") {
      EXPECT_GT(m["labels_checked"].get<int>(), 0) << m;
    }
  EXPECT_TRUE(fs::exists(dir / "j1/learning_curve.png"));
  EXPECT_NE(testing_common::slurp(dir / "j1/reproduce.sh").find("augscope benefit --scene"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(BenefitCommand, BadInputIsOneLineExitTwoAndNoOutput) {
  const fs::path dir = testing_common::freshDir("benefit_bad");
  const std::string scene = (testing_common::sourceDir() / "scenes/engine_bay.json").string();
  const fs::path out = dir / "out";
  testing_common::expectRefused(
      {"benefit", "--scene", scene, "--methods", "none,noise", "--out", out.string()},
      "unknown method 'noise'", out);
  testing_common::expectRefused(
      {"benefit", "--scene", scene, "--originals", "0,25", "--out", out.string()},
      "--originals must be at least 1, got 0", out);
  const fs::path bare =
      testing_common::writeSceneCopy(dir / "bare", [](nlohmann::json& s) { s.erase("examples"); });
  testing_common::expectRefused(
      {"benefit", "--scene", bare.string(), "--quick", "--out", out.string()},
      "names no examples folder", out);
  testing_common::expectRefused(
      {"benefit", "--scene", (dir / "missing.json").string(), "--out", out.string()},
      "missing.json", out);
  fs::remove_all(dir);
}

}  // namespace
