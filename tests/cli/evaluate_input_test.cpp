// `augscope evaluate` refuses bad input before it scores or draws anything: a missing run and a
// bad --shard each give one line naming it, exit code 2 and no output folder.
#include <gtest/gtest.h>

#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::lineCount;
using testing_common::runAugscope;
using testing_common::sourceDir;
using testing_common::testCacheDir;

TEST(EvaluateCommandInput, RejectsAMissingRun) {
  const fs::path root = testing_common::freshDir("evaluate_missing");
  const fs::path out = root / "out";
  const auto r = runAugscope({"evaluate", (root / "no_such_run").string(), "--cache",
                              testCacheDir(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_run"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(root);
}

TEST(ShardedEvaluateInput, BadShardExitsTwoWithOneLine) {
  const fs::path out = testing_common::freshDir("evaluate_bad_shard") / "out";
  const auto r = runAugscope({"evaluate", (sourceDir() / "assets/examples").string(), "--shard",
                              "0/2", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(out.parent_path());
}

}  // namespace
