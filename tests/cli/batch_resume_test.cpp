// `batch --resume` after a SIGKILL at points of its progress finishes the killed batch into exactly
// what an uninterrupted run writes (every file byte for byte; augmentations.json apart from its
// "timing"), and refuses to continue a run made with other settings.
#include <gtest/gtest.h>

#include "cli/crash_safety.h"

namespace {

namespace fs = std::filesystem;
using namespace crash_safety;
using testing_common::runAugscope;

TEST(BatchResume, FinishesAKilledBatchIntoTheUninterruptedResult) {
  const fs::path root = testing_common::freshDir("resume");
  const BatchInput batch = makeBatchInput(root);
  // At the trials' depth: the runs name the scene by a relative path.
  const fs::path reference = root / "reference" / "out";
  ASSERT_EQ(runAugscope(batch.args(reference)).exit_code, 0);
  const auto expected = outputsOf(reference);
  ASSERT_GE(expected.size(), 6u);

  bool skipped_some = false;
  int killed = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const fs::path out = root / ("trial" + std::to_string(trial)) / "out";
    fs::create_directories(out.parent_path());
    if (trial == 0) {
      // Kill right after the first example is complete, so resume has something to skip.
      const pid_t pid = spawnAugscope(batch.args(out), out.parent_path() / "batch.log");
      int status = 0;
      bool ended = false;
      while (!ended) {
        ended = waitpid(pid, &status, WNOHANG) == pid;
        bool any = false;
        if (fs::exists(out)) {
          for (const auto& e : fs::directory_iterator(out))
            any = any || fs::exists(e.path() / "augmentations.json");
        }
        if (any) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      if (!ended) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
      }
    } else {
      // Then at its 1st, 3rd and 5th output under a temporary name (one that lives for
      // microseconds can be missed: a batch that ends first is resumed as it is).
      killed += runAndKillAt(batch.args(out), out.parent_path(), {2 * trial - 1, 0},
                             out.parent_path() / "batch.log");
    }
    std::vector<std::string> args = batch.args(out);
    args.push_back("--resume");
    const auto r = runAugscope(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    if (r.out.find("batch --resume: 0 of") == std::string::npos) skipped_some = true;
    EXPECT_EQ(outputsOf(out), expected) << "trial " << trial << ": " << r.out;
  }
  EXPECT_TRUE(skipped_some) << "no resume found a finished example to skip";
  EXPECT_GE(killed, 1) << "no batch was killed at its kill points";
  fs::remove_all(root);
}

TEST(BatchResume, RefusesToContinueARunWithOtherSettings) {
  const fs::path root = testing_common::freshDir("resume_settings");
  const BatchInput batch = makeBatchInput(root);
  const fs::path out = root / "out";
  ASSERT_EQ(runAugscope(batch.args(out)).exit_code, 0);
  const auto before = outputsOf(out);
  std::vector<std::string> args = batch.args(out);
  args[3] = "5";  // -n 5 instead of 4
  args.push_back("--resume");
  const auto r = runAugscope(args);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("made with different settings (/settings/count is 4, this run 5)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(outputsOf(out), before);
  // The same settings resume to nothing left to do.
  args[3] = "4";
  const auto again = runAugscope(args);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("batch --resume: 3 of 3 examples already complete"), std::string::npos)
      << again.out;
  EXPECT_EQ(outputsOf(out), before);
  fs::remove_all(root);
}

}  // namespace
