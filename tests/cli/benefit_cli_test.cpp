// `augscope benefit`: the same numbers for the same seed whatever the thread count, the --quick
// run fills every cell of its table and writes every file it names, and bad input is refused.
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
  return {"benefit",
          "--scene",
          (testing_common::sourceDir() / "scenes/engine_bay.json").string(),
          "--quick",
          "-j",
          threads,
          "--cache",
          testing_common::testCacheDir(),
          "--out",
          out.string()};
}

// The same code paths as --quick at a fraction of its cost.
std::vector<std::string> smallArgs(const fs::path& out, const std::string& threads) {
  std::vector<std::string> args = quickArgs(out, threads);
  args.insert(args.end(), {"--originals", "4,8", "--pool", "8", "--test", "20", "--seeds", "2",
                           "--augmentations", "1", "--steps", "100"});
  return args;
}

nlohmann::json resultsWithoutTimes(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(testing_common::slurp(dir / "benefit.json"));
  j.erase("seconds");
  for (auto& m : j["augmentation"]) m.erase("worker_seconds");
  return j;
}

TEST(BenefitCommand, AnyThreadCountGivesTheSameNumbers) {
  const fs::path dir = testing_common::freshDir("benefit_threads");
  const auto one = runAugscope(smallArgs(dir / "j1", "1"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto two = runAugscope(smallArgs(dir / "j2", "2"));
  ASSERT_EQ(two.exit_code, 0) << two.err;
  for (const char* file : {"benefit.csv", "table.md"})
    EXPECT_EQ(testing_common::slurp(dir / "j1" / file), testing_common::slurp(dir / "j2" / file))
        << file;
  const nlohmann::json a = resultsWithoutTimes(dir / "j1"), b = resultsWithoutTimes(dir / "j2");
  EXPECT_EQ(a, b);
  EXPECT_EQ(a["results"].size(), size_t(2 * 4));  // not two empty tables
}

TEST(BenefitCommand, QuickRunFillsEveryCellOfTheTable) {
  const fs::path dir = testing_common::freshDir("benefit_quick");
  // The sanitizer build runs the small variant: the same code paths.
  const auto run =
      runAugscope(testing_common::kSanitizedBuild ? smallArgs(dir, "2") : quickArgs(dir, "2"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json a = resultsWithoutTimes(dir);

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
  EXPECT_TRUE(fs::exists(dir / "learning_curve.png"));
  EXPECT_NE(testing_common::slurp(dir / "reproduce.sh").find("augscope benefit --scene"),
            std::string::npos);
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
