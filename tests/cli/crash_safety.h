// Helpers of the crash-safety tests (crash_safety_gl_test.cpp, batch_resume_test.cpp): start
// augscope and SIGKILL it, and check that every final-named output file is complete.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "augment/trace_file.h"
#include "common/run_command.h"

namespace crash_safety {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

using Clock = std::chrono::steady_clock;

// Starts augscope with output to files; returns its pid.
inline pid_t spawnAugscope(const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  const std::string program = testing_common::augscopeBinary().string();
  std::vector<std::string> argv_s{program};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

inline bool isTemporary(const fs::path& p) {
  return p.filename().string().front() == '.';
}

// Where a run is killed: once the n-th temporary file or folder (a name starting with '.') has
// appeared under the watched folder and the run's log (its stderr) holds at least `log_lines`
// lines. A point in the command's progress, not in time: the same on a fast and a slow machine.
struct KillPoint {
  int nth_temporary = 1;
  int log_lines = 0;
};

// Whether the run has reached `at`; `seen` collects the temporaries found so far.
inline bool reached(const fs::path& watch, const fs::path& log, const KillPoint& at,
                    std::set<fs::path>& seen) {
  std::error_code ec;
  // Files come and go while this walks: an error ends this walk, the next one starts afresh.
  for (auto it = fs::recursive_directory_iterator(watch, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (isTemporary(it->path())) seen.insert(it->path());
  }
  if (static_cast<int>(seen.size()) < at.nth_temporary) return false;
  if (at.log_lines == 0) return true;
  std::ifstream in(log);
  int lines = 0;
  for (std::string line; lines < at.log_lines && std::getline(in, line);) ++lines;
  return lines >= at.log_lines;
}

// Runs the command and SIGKILLs it at `at` under `watch`; true if it was killed there, false if
// it ended first.
inline bool runAndKillAt(const std::vector<std::string>& args, const fs::path& watch,
                         const KillPoint& at, const fs::path& log) {
  const pid_t pid = spawnAugscope(args, log);
  EXPECT_GT(pid, 0);
  std::set<fs::path> seen;
  int status = 0;
  for (;;) {
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    if (reached(watch, log, at, seen)) break;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status);
}

// Every final-named file under dir is complete; returns how many were checked.
inline int checkFinalFiles(const fs::path& dir) {
  int checked = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file() || isTemporary(entry.path())) continue;
    if (entry.path().filename() == "filler") continue;  // FullDisk's
    const fs::path& p = entry.path();
    const std::string ext = p.extension().string();
    SCOPED_TRACE(p.string());
    if (ext == ".json") {
      EXPECT_TRUE(nlohmann::json::accept(slurp(p)));
    } else if (ext == ".csv") {
      const std::string text = slurp(p);
      EXPECT_TRUE(!text.empty() && text.back() == '\n');
    } else if (ext == ".bin") {
      EXPECT_NO_THROW(augment::decodeTraceFile(slurp(p), p));
    } else if (ext == ".mp4") {
      cv::VideoCapture video(p.string(), cv::CAP_FFMPEG);
      EXPECT_TRUE(video.isOpened());
      const int stated = static_cast<int>(video.get(cv::CAP_PROP_FRAME_COUNT));
      int decoded = 0;
      for (cv::Mat frame; video.read(frame);) ++decoded;
      EXPECT_GT(decoded, 0);
      EXPECT_EQ(decoded, stated);
    } else if (ext == ".png") {
      EXPECT_FALSE(cv::imread(p.string(), cv::IMREAD_UNCHANGED).empty());
    } else {
      ADD_FAILURE() << "unexpected output file";
    }
    ++checked;
  }
  return checked;
}

// Files under dir by relative path; augmentations.json without "timing" (the only part two runs
// with the same seed may differ in).
inline std::map<std::string, std::string> outputsOf(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::string contents = slurp(entry.path());
    if (entry.path().filename() == "augmentations.json") {
      nlohmann::json j = nlohmann::json::parse(contents);
      j.erase("timing");
      contents = j.dump();
    }
    files[fs::relative(entry.path(), dir).string()] = contents;
  }
  return files;
}

// Three recordings in their own folder, with the bundled scene's absolute path.
struct BatchInput {
  fs::path folder;
  std::vector<std::string> args(const fs::path& out) const {
    return {"batch",   folder.string(),
            "-n",      "4",
            "--seed",  "3",
            "-j",      "2",
            "--scene", (sourceDir() / "scenes/engine_bay.json").string(),
            "--out",   out.string()};
  }
};

inline BatchInput makeBatchInput(const fs::path& root) {
  BatchInput in{root / "recordings"};
  fs::create_directories(in.folder);
  for (const char* name : {"draped_engine", "hanging_free", "on_platform"}) {
    fs::copy_file(testing_common::examplePath(name), in.folder / (std::string(name) + ".json"));
  }
  return in;
}

}  // namespace crash_safety
