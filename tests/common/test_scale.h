// How large the heaviest property tests are. Sanitizer builds run every test 5 to 20 times slower;
// there those tests check fewer draws or scenes (the same code paths, which is what ASan and UBSan
// look at), and the normal build checks the full count.
#pragma once

namespace testing_common {

#ifdef AUGSCOPE_SANITIZED_TESTS
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif

// `full` in the normal build, `sanitized` in a sanitizer build.
constexpr int testScale(int full, int sanitized) {
  return kSanitizedBuild ? sanitized : full;
}

}  // namespace testing_common
