// InputError: the one exception type for bad input (a missing file, malformed JSON, NaNs, a wrong
// point count, unreachable IK). Its message is one line that names the file, the key path and the
// problem, e.g. "engine_bay.json: workspace.min has 2 values, expected 3". Loaders of every layer
// throw it to their caller; cli/ turns it into a message on stderr and exit code 2. Bugs (broken
// invariants) use AUGSCOPE_CHECK instead, which prints the values and aborts.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace core {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  // "FILE: message", with FILE shortened to its name for readability.
  InputError(const std::filesystem::path& file, const std::string& message)
      : std::runtime_error(file.filename().string() + ": " + message) {}
};

}  // namespace core

#define AUGSCOPE_CHECK(cond, ...)                                                   \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond); \
      std::fprintf(stderr, __VA_ARGS__);                                            \
      std::fprintf(stderr, "\n");                                                   \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)
