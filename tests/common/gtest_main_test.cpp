// The test main's exit codes (common/gtest_main.cpp), found by running this binary on its probe.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "common/run_command.h"
#include "common/scoped_env.h"

namespace {

// Passes, skips or fails as AUGSCOPE_EXIT_CODE_PROBE says; in ctest's own run (unset) it passes.
TEST(ExitCodeProbe, DoesWhatItIsTold) {
  const char* what = std::getenv("AUGSCOPE_EXIT_CODE_PROBE");
  if (what == nullptr) return;
  if (std::string(what) == "skip") GTEST_SKIP() << "told to skip";
  if (std::string(what) == "fail") FAIL() << "told to fail";
}

int probeExitCode(const char* what, bool ci) {
  const testing_common::ScopedEnv probe("AUGSCOPE_EXIT_CODE_PROBE", what);
  const testing_common::ScopedEnv in_ci("CI", ci ? "true" : nullptr);
  return testing_common::runProgram("/proc/self/exe", {"--gtest_filter=ExitCodeProbe.*"}).exit_code;
}

TEST(GtestMain, TellsASkipFromAPassAndAFailure) {
  EXPECT_EQ(probeExitCode("pass", false), 0);
  EXPECT_EQ(probeExitCode("skip", false), AUGSCOPE_SKIPPED_EXIT_CODE);
  EXPECT_EQ(probeExitCode("fail", false), 1);
}

TEST(GtestMain, FailsASkipUnderCi) {
  EXPECT_EQ(probeExitCode("skip", true), 1);
  EXPECT_EQ(probeExitCode("pass", true), 0);
}

}  // namespace
