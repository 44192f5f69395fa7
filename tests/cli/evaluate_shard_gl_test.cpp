// `augscope evaluate RUN... --shard I/N` and `augscope merge`: N evaluate shards merged write the
// bytes of one unsharded evaluate (every file, both figures included) whatever N, also when several
// batches augment the same recordings (each original is scored once); the shards' scores cover
// the run list disjointly; merge refuses shards of other settings, missing or repeated ones with
// one line, exit 2 and no output.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "common/expect_refused.h"
#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::filesIn;
using testing_common::lineCount;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;
using testing_common::testCacheDir;

const std::vector<std::string> kOutputs = {"evaluation.json", "evaluation.csv",      "examples.csv",
                                           "worst.txt",       "resim_histogram.png", "map.png"};

// Two batches (optimize and the Gaussian baseline) of every bundled recording, 2 augmentations
// each: 18 runs, each recording in two of them.
class ShardedEvaluateCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(testing_common::freshDir("evaluate_shards"));
    for (const char* method : {"optimize", "gaussian"}) {
      const auto r = runAugscope({"batch", (sourceDir() / "assets/examples").string(), "-n", "2",
                                  "--seed", "1", "--method", method, "--no-trace", "--cache",
                                  testCacheDir(), "--out", (*root_ / method).string()});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static testing_common::CommandResult evaluate(const fs::path& out,
                                                std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"evaluate",
                                     (*root_ / "optimize").string(),
                                     (*root_ / "gaussian").string(),
                                     "--cache",
                                     testCacheDir(),
                                     "--bootstrap",
                                     "100",
                                     "--include-rejected",
                                     "--out",
                                     out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return runAugscope(args);
  }
  // Shards 1..N; the last gets `odd_extra` too.
  static std::vector<std::string> shards(int n, const std::string& tag,
                                         std::vector<std::string> odd_extra = {}) {
    std::vector<std::string> dirs;
    for (int i = 1; i <= n; ++i) {
      const fs::path dir = *root_ / (tag + std::to_string(i));
      std::vector<std::string> extra = {"--shard", std::to_string(i) + "/" + std::to_string(n)};
      if (i == n) extra.insert(extra.end(), odd_extra.begin(), odd_extra.end());
      const auto r = evaluate(dir, extra);
      EXPECT_EQ(r.exit_code, 0) << r.err;
      dirs.push_back(dir.string());
    }
    return dirs;
  }
  static testing_common::CommandResult merge(std::vector<std::string> dirs, const fs::path& out) {
    dirs.insert(dirs.begin(), "merge");
    dirs.insert(dirs.end(), {"--out", out.string()});
    return runAugscope(dirs);
  }
  static fs::path* root_;
};
fs::path* ShardedEvaluateCommand::root_ = nullptr;

TEST_F(ShardedEvaluateCommand, MergedShardsEqualTheUnshardedEvaluation) {
  const fs::path single = *root_ / "single";
  const auto r = evaluate(single);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(filesIn(single),
            (std::vector<std::string>{"evaluation.csv", "evaluation.json", "examples.csv",
                                      "map.png", "resim_histogram.png", "worst.txt"}));
  for (int n : {2, 3}) {
    // (Appended, not "n" + to_string(n): GCC 12 -O2 warns -Wrestrict on that falsely.)
    std::string tag = "n";
    tag += std::to_string(n);
    tag += '_';
    std::vector<std::string> dirs = shards(n, tag);
    std::reverse(dirs.begin(), dirs.end());  // any order of arguments
    const fs::path merged = *root_ / (tag + "merged");
    const auto m = merge(dirs, merged);
    ASSERT_EQ(m.exit_code, 0) << m.err;
    EXPECT_NE(m.out.find("| gaussian |"), std::string::npos) << m.out;  // the printed table
    ASSERT_EQ(filesIn(merged), filesIn(single)) << "N = " << n;
    for (const std::string& f : kOutputs)
      EXPECT_EQ(slurp(merged / f), slurp(single / f)) << f << ", N = " << n;
  }
  // 1 header + 9 originals (once, though two batches augment each) + 36 augmentations.
  const std::string examples = slurp(single / "examples.csv");
  EXPECT_EQ(std::count(examples.begin(), examples.end(), '\n'), 46);
}

TEST_F(ShardedEvaluateCommand, ShardsScoreDisjointRunsCoveringTheList) {
  std::set<std::string> all;
  size_t total = 0;
  for (const std::string& dir : shards(4, "cover_")) {
    const nlohmann::json manifest = nlohmann::json::parse(slurp(fs::path(dir) / "shard.json"));
    EXPECT_EQ(manifest.at("kind"), "evaluate");
    EXPECT_EQ(manifest.at("run").at("files").size(), 18u);
    const nlohmann::json scores = nlohmann::json::parse(slurp(fs::path(dir) / "scores.json"));
    EXPECT_EQ(scores.at("runs").size(), manifest.at("runs").size()) << dir;
    for (const auto& run : scores.at("runs")) {
      EXPECT_EQ(run.at("augmentations").size(), 2u);
      EXPECT_EQ(run.at("position").get<int>() % 4, std::stoi(dir.substr(dir.size() - 1)) - 1);
    }
    for (const auto& run : manifest.at("runs")) all.insert(run.get<std::string>());
    total += manifest.at("runs").size();
  }
  EXPECT_EQ(total, 18u);
  EXPECT_EQ(all.size(), 18u) << "a run in two shards";
}

TEST_F(ShardedEvaluateCommand, MergeRefusesShardsOfOtherSettingsAndWritesNothing) {
  const std::vector<std::string> good = shards(2, "good_");
  const std::vector<std::string> seed = shards(2, "seed_", {"--seed", "9"});
  const std::vector<std::string> worst = shards(2, "worst_", {"--worst", "3"});
  struct Case {
    std::vector<std::string> shards;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{good[0], seed[1]}, "run.seed is 9"},
      {{good[0], worst[1]}, "run.worst is 3"},
      {{good[0]}, "shard(s) 2 of 2 are missing"},
      {{good[0], good[1], good[0]}, "given twice"},
  };
  for (const Case& c : cases)
    testing_common::expectMergeRefused(c.shards, c.message, *root_ / "refused");
  // A shard whose scores are damaged: refused before anything is written.
  const fs::path damaged = *root_ / "damaged2";
  fs::create_directories(damaged);
  fs::copy_file(fs::path(good[1]) / "shard.json", damaged / "shard.json");
  nlohmann::json scores = nlohmann::json::parse(slurp(fs::path(good[1]) / "scores.json"));
  scores["runs"][0]["position"] = 0;  // shard 2's first run is at position 1
  { std::ofstream(damaged / "scores.json") << scores.dump(); }
  testing_common::expectMergeRefused({good[0], damaged.string()}, "is not in the shards' run list",
                                     *root_ / "refused_damaged");
}

}  // namespace
