// runAugscope: runs the built `augscope` binary (path from $AUGSCOPE_BINARY, set by ctest) with the
// given arguments, without a shell, and captures its exit code, stdout and stderr.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace testing_common {

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::filesystem::path augscopeBinary() {
  if (const char* env = std::getenv("AUGSCOPE_BINARY")) return env;
#ifdef AUGSCOPE_BINARY_PATH
  return AUGSCOPE_BINARY_PATH;
#else
  return "augscope";
#endif
}

inline std::filesystem::path sourceDir() {
  if (const char* env = std::getenv("AUGSCOPE_SOURCE_DIR")) return env;
#ifdef AUGSCOPE_SOURCE_DIR_PATH
  return AUGSCOPE_SOURCE_DIR_PATH;
#endif
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
}

// assets/examples/NAME.json, a bundled recording.
inline std::filesystem::path examplePath(const std::string& name) {
  return sourceDir() / "assets/examples" / (name + ".json");
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `program args...`; stdout/stderr go through temporary files (no pipes to deadlock on).
inline CommandResult runProgram(const std::filesystem::path& program,
                                const std::vector<std::string>& args) {
  const std::filesystem::path tmp = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(std::rand());
  const std::filesystem::path out = tmp / ("augscope_out_" + tag),
                              err = tmp / ("augscope_err_" + tag);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> argv_s{program.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  CommandResult r;
  pid_t pid = 0;
  if (posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ) == 0) {
    int status = 0;
    waitpid(pid, &status, 0);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  posix_spawn_file_actions_destroy(&actions);
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

inline CommandResult runAugscope(const std::vector<std::string>& args) {
  return runProgram(augscopeBinary(), args);
}

#ifdef AUGSCOPE_TEST_CACHE_PATH
// The SDF cache folder every test shares (build/test-cache), so the bay's field is built once.
inline std::string testCacheDir() {
  return AUGSCOPE_TEST_CACHE_PATH;
}
#endif

// Lines in a command's output (the one-line error rule).
inline int lineCount(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

// The names in a folder (not recursive), sorted.
inline std::vector<std::string> filesIn(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Removes `dir` when the test process exits, so that passing runs leave nothing in the temp dir;
// AUGSCOPE_KEEP_TEST_DIRS=1 keeps everything for a look after a failure.
inline void removeAtExit(const std::filesystem::path& dir) {
  static std::mutex mutex;
  static std::vector<std::filesystem::path> dirs;
  const std::lock_guard lock(mutex);
  if (dirs.empty()) {
    std::atexit([] {
      const char* keep = std::getenv("AUGSCOPE_KEEP_TEST_DIRS");
      if (keep && std::string(keep) == "1") return;
      const std::lock_guard held(mutex);
      std::error_code ignored;
      for (const auto& d : dirs) std::filesystem::remove_all(d, ignored);
    });
  }
  dirs.push_back(dir);
}

// A fresh empty folder under the temp dir, removed when the process exits (removeAtExit).
inline std::filesystem::path freshDir(const std::string& name) {
  const auto d =
      std::filesystem::temp_directory_path() /
      ("augscope_" + name + "_" + std::to_string(::getpid()) + "_" + std::to_string(std::rand()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  removeAtExit(d);
  return d;
}

}  // namespace testing_common
