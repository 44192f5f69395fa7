// Skipping a test because a tool or permission is missing is allowed on a developer's machine and
// a failure in CI (CI=true), where scripts/install_deps.sh installs everything a test needs: a
// suite must not pass there by skipping.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

namespace testing_common {

inline bool inCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::strcmp(ci, "true") == 0;
}

}  // namespace testing_common

// Returns from the test: FAIL under CI=true, GTEST_SKIP elsewhere.
#define AUGSCOPE_SKIP_UNLESS_CI(message)                   \
  do {                                                     \
    if (testing_common::inCi()) {                          \
      FAIL() << "(CI=true: no test may skip) " << message; \
    } else {                                               \
      GTEST_SKIP() << message;                             \
    }                                                      \
  } while (0)
