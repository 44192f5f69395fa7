// ScopedEnv: sets (or unsets) an environment variable for a scope, then restores it, also when an
// ASSERT leaves the test early: the tests of one group share a process (tests/CMakeLists.txt).
#pragma once

#include <cstdlib>
#include <optional>
#include <string>

namespace testing_common {

// value nullptr unsets the variable.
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

}  // namespace testing_common
