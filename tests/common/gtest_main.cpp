// The main of every test binary. ctest runs a binary once per group of tests
// (tests/CMakeLists.txt), so a skip must be told apart from a pass by the exit code, not by the
// output: a group whose output says SKIPPED may also hold a failure. Exit codes: 0 all ran and
// passed, 1 a test failed, kSkippedExitCode every test passed or skipped and at least one skipped
// (ctest's SKIP_RETURN_CODE). Under CI=true a skip is a failure, whatever skipped it.
#include <gtest/gtest.h>

#include <cstdio>

#include "common/skip_unless_ci.h"

namespace {

constexpr int kSkippedExitCode = AUGSCOPE_SKIPPED_EXIT_CODE;  // ctest's SKIP_RETURN_CODE

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (RUN_ALL_TESTS() != 0) return 1;
  const int skipped = ::testing::UnitTest::GetInstance()->skipped_test_count();
  if (skipped == 0) return 0;
  if (testing_common::inCi()) {
    std::fprintf(stderr, "CI=true: %d test(s) skipped, and no test may skip\n", skipped);
    return 1;
  }
  return kSkippedExitCode;
}
