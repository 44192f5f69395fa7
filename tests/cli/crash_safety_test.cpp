// Crash-safe outputs: `augment`, `batch` and `video` killed with SIGKILL at seeded random moments
// leave no partial file under a final name (every final-named JSON parses, every CSV ends in a
// full line, every MP4 decodes to its stated frame count, every PNG decodes); `batch --resume`
// then finishes the killed batch into exactly what an uninterrupted run writes (every file byte
// for byte; augmentations.json apart from its "timing"), refuses to continue a run made with other
// settings, and a full disk (a small tmpfs, when mounting is permitted) gives one error line, a
// non-zero exit and no corrupt final-named file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "common/run_command.h"
#include "common/skip_unless_ci.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

using Clock = std::chrono::steady_clock;

fs::path example(const std::string& name) {
  return sourceDir() / "assets/examples" / (name + ".json");
}

// Starts augscope with output to files; returns its pid.
pid_t spawnAugscope(const std::vector<std::string>& args, const fs::path& log) {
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

// Runs the command, SIGKILLs it after `delay` (unless it ended before); true if it was killed.
bool runAndKill(const std::vector<std::string>& args, std::chrono::milliseconds delay,
                const fs::path& log) {
  const pid_t pid = spawnAugscope(args, log);
  EXPECT_GT(pid, 0);
  const auto deadline = Clock::now() + delay;
  int status = 0;
  while (Clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status);
}

// Wall time of an uninterrupted run, to spread the kill moments over it.
std::chrono::milliseconds timeRun(const std::vector<std::string>& args) {
  const auto start = Clock::now();
  const auto r = runAugscope(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
}

bool isTemporary(const fs::path& p) {
  return p.filename().string().front() == '.';
}

// Every final-named file under dir is complete; returns how many were checked.
int checkFinalFiles(const fs::path& dir) {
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
std::map<std::string, std::string> outputsOf(const fs::path& dir) {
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

BatchInput makeBatchInput(const fs::path& root) {
  BatchInput in{root / "recordings"};
  fs::create_directories(in.folder);
  for (const char* name : {"draped_engine", "hanging_free", "on_platform"}) {
    fs::copy_file(example(name), in.folder / (std::string(name) + ".json"));
  }
  return in;
}

TEST(KilledCommands, LeaveNoPartialFileUnderAFinalName) {
  const fs::path root = testing_common::freshDir("kill");
  std::mt19937 rng(8);  // seeded: the same kill moments on every run
  const std::vector<std::string> augment_args = {
      "augment", example("draped_engine").string(), "-n", "5", "--seed", "2"};
  auto withOut = [](std::vector<std::string> args, const fs::path& out) {
    args.insert(args.end(), {"--out", out.string()});
    return args;
  };
  const fs::path reference = root / "reference";
  const auto augment_time = timeRun(withOut(augment_args, reference));
  const BatchInput batch = makeBatchInput(root);
  const auto batch_time = timeRun(batch.args(root / "batch_reference"));
  const std::vector<std::string> video_args = {
      "video",   reference.string(),  "--aug", "0",      "--size",
      "320x240", "--frames-per-step", "1",     "--hold", "0.2"};
  const auto video_time = timeRun(withOut(video_args, root / "reference.mp4"));

  int killed = 0, checked = 0;
  for (int trial = 0; trial < 4; ++trial) {
    auto moment = [&](std::chrono::milliseconds total) {
      return std::chrono::milliseconds(
          std::uniform_int_distribution<long>(0, static_cast<long>(total.count()))(rng));
    };
    const fs::path dir = root / ("trial" + std::to_string(trial));
    fs::create_directories(dir / "video");
    // A second run into a folder that holds a complete earlier run is the harder case: old and
    // new files must never mix under final names.
    fs::copy(reference, dir / "augment", fs::copy_options::recursive);
    killed += runAndKill(withOut(augment_args, dir / "augment"), moment(augment_time),
                         dir / "augment.log");
    killed += runAndKill(batch.args(dir / "batch"), moment(batch_time), dir / "batch.log");
    killed += runAndKill(withOut(video_args, dir / "video" / "aug.mp4"), moment(video_time),
                         dir / "video.log");
    checked += checkFinalFiles(dir / "augment") + checkFinalFiles(dir / "batch") +
               checkFinalFiles(dir / "video");
  }
  EXPECT_GE(killed, 6) << "too few runs were killed before they ended to test anything";
  EXPECT_GT(checked, 0);
  fs::remove_all(root);
}

TEST(BatchResume, FinishesAKilledBatchIntoTheUninterruptedResult) {
  const fs::path root = testing_common::freshDir("resume");
  const BatchInput batch = makeBatchInput(root);
  const fs::path reference = root / "reference";
  const auto batch_time = timeRun(batch.args(reference));
  const auto expected = outputsOf(reference);
  ASSERT_GE(expected.size(), 6u);

  std::mt19937 rng(8);
  bool skipped_some = false;
  for (int trial = 0; trial < 4; ++trial) {
    const fs::path out = root / ("trial" + std::to_string(trial));
    if (trial == 0) {
      // Kill right after the first example is complete, so resume has something to skip.
      const pid_t pid = spawnAugscope(batch.args(out), root / "trial0.log");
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
      runAndKill(batch.args(out),
                 std::chrono::milliseconds(std::uniform_int_distribution<long>(
                     0, static_cast<long>(batch_time.count()))(rng)),
                 root / "kill.log");
    }
    std::vector<std::string> args = batch.args(out);
    args.push_back("--resume");
    const auto r = runAugscope(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    if (r.out.find("batch --resume: 0 of") == std::string::npos) skipped_some = true;
    EXPECT_EQ(outputsOf(out), expected) << "trial " << trial << ": " << r.out;
  }
  EXPECT_TRUE(skipped_some) << "no resume found a finished example to skip";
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

// A tmpfs of `kib` KiB at dir, unmounted by the destructor; mounted() is false when not permitted.
struct SmallDisk {
  fs::path dir;
  bool ok = false;
  SmallDisk(fs::path d, int kib) : dir(std::move(d)) {
    fs::create_directories(dir);
    ok = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + std::to_string(kib) + "k").c_str()) ==
         0;
  }
  ~SmallDisk() {
    if (ok) ::umount(dir.c_str());
  }
  bool mounted() const { return ok; }
};

// Exit code 2 and one error line naming the cause (stderr may also hold a progress bar line).
void expectOneLineDiskError(const testing_common::CommandResult& r) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  std::istringstream lines(r.err);
  int errors = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.find("augscope: error: ") == std::string::npos) continue;
    ++errors;
    EXPECT_NE(line.find("No space left on device"), std::string::npos) << line;
  }
  EXPECT_EQ(errors, 1) << r.err;
}

// No temporary file may survive a failed write either.
int temporariesUnder(const fs::path& dir) {
  int n = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) n += isTemporary(entry.path());
  return n;
}

TEST(FullDisk, GivesOneErrorLineAndNoCorruptFile) {
  const fs::path root = testing_common::freshDir("full_disk");
  const fs::path run = root / "run";
  ASSERT_EQ(runAugscope({"augment", example("draped_engine").string(), "-n", "3", "--seed", "1",
                         "--out", run.string()})
                .exit_code,
            0);
  const BatchInput batch = makeBatchInput(root);
  {
    SmallDisk disk(root / "disk", 64);
    if (!disk.mounted()) {
      const std::string reason = strerror(errno);
      fs::remove_all(root);
      AUGSCOPE_SKIP_UNLESS_CI("cannot mount a tmpfs here (needs root / CAP_SYS_ADMIN): " << reason);
    }
    // augment: the traces of 3 augmentations do not fit in 64 KiB.
    expectOneLineDiskError(runAugscope({"augment", example("draped_engine").string(), "-n", "3",
                                        "--seed", "1", "--out", (disk.dir / "run").string()}));
    checkFinalFiles(disk.dir);
    EXPECT_FALSE(fs::exists(disk.dir / "run/augmentations.json"));
    // Fill the rest of the disk, then render, video and batch into it.
    {
      std::ofstream filler(disk.dir / "filler", std::ios::binary);
      const std::string block(4096, 'x');
      while (filler.write(block.data(), block.size())) {
      }
    }
    expectOneLineDiskError(runAugscope({"render", run.string(), "--layout", "step", "--size",
                                        "320x240", "--out", (disk.dir / "step.png").string()}));
    expectOneLineDiskError(
        runAugscope({"video", run.string(), "--aug", "0", "--size", "320x240", "--frames-per-step",
                     "1", "--hold", "0.2", "--out", (disk.dir / "aug.mp4").string()}));
    expectOneLineDiskError(runAugscope(batch.args(disk.dir / "batch")));
    checkFinalFiles(disk.dir);
    EXPECT_EQ(temporariesUnder(disk.dir), 0);
    EXPECT_FALSE(fs::exists(disk.dir / "step.png"));
    EXPECT_FALSE(fs::exists(disk.dir / "aug.mp4"));
  }
  fs::remove_all(root);
}

}  // namespace
