// The test main's exit codes (common/gtest_main.cpp), found by running this binary on its probe.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "common/run_command.h"

namespace {

// Passes, skips or fails as AUGSCOPE_EXIT_CODE_PROBE says; in ctest's own run (unset) it passes.
TEST(ExitCodeProbe, DoesWhatItIsTold) {
  const char* what = std::getenv("AUGSCOPE_EXIT_CODE_PROBE");
  if (what == nullptr) return;
  if (std::string(what) == "skip") GTEST_SKIP() << "told to skip";
  if (std::string(what) == "fail") FAIL() << "told to fail";
}

// Sets an environment variable for the lifetime of the object, then restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr) {
      ::setenv(name, value, 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

int probeExitCode(const char* what, bool ci) {
  const ScopedEnv probe("AUGSCOPE_EXIT_CODE_PROBE", what);
  const ScopedEnv in_ci("CI", ci ? "true" : nullptr);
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
