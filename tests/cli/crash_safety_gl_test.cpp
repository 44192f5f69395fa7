// Crash-safe outputs of the commands that draw: `augment`, `batch` and `video` killed with SIGKILL
// at points of their progress (the n-th output under a temporary name, the n-th line of the
// video's progress) leave no partial file under a final name (every final-named JSON parses, every
// CSV ends in a full line, every MP4 decodes to its stated frame count, every PNG decodes), and a
// full disk (a small tmpfs) gives one error line, exit code 2 and no corrupt final-named file from
// augment, render, video and batch. Under CI=true a tmpfs that cannot be mounted fails the test
// instead of skipping it.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>

#include "cli/crash_safety.h"
#include "common/skip_unless_ci.h"

namespace {

namespace fs = std::filesystem;
using namespace crash_safety;
using testing_common::runAugscope;

TEST(KilledCommands, LeaveNoPartialFileUnderAFinalName) {
  const fs::path root = testing_common::freshDir("kill");
  const std::vector<std::string> augment_args = {
      "augment", testing_common::examplePath("draped_engine").string(), "-n", "5", "--seed", "2"};
  auto withOut = [](std::vector<std::string> args, const fs::path& out) {
    args.insert(args.end(), {"--out", out.string()});
    return args;
  };
  const fs::path reference = root / "reference";
  ASSERT_EQ(runAugscope(withOut(augment_args, reference)).exit_code, 0);
  const BatchInput batch = makeBatchInput(root);
  const std::vector<std::string> video_args = {
      "video",   reference.string(),  "--aug", "0",      "--size",
      "320x240", "--frames-per-step", "1",     "--hold", "0.2"};
  ASSERT_EQ(runAugscope(withOut(video_args, root / "reference.mp4")).exit_code, 0);

  // Kill points in each command's progress: augment and batch at their first, second, ... output
  // written under a temporary name; video, whose temporary MP4 holds only its header until the
  // encoder's last packets, once its progress (a line per tenth of the frames) has reached 2, 4,
  // 6 and 8 lines.
  std::map<std::string, int> killed;
  int checked = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const fs::path dir = root / ("trial" + std::to_string(trial));
    // A second run into a folder that holds a complete earlier run is the harder case: old and
    // new files must never mix under final names.
    fs::create_directories(dir / "augment");
    fs::copy(reference, dir / "augment" / "run", fs::copy_options::recursive);
    killed["augment"] += runAndKillAt(withOut(augment_args, dir / "augment" / "run"),
                                      dir / "augment", {trial + 1, 0}, dir / "augment.log");
    fs::create_directories(dir / "batch");
    killed["batch"] += runAndKillAt(batch.args(dir / "batch" / "out"), dir / "batch",
                                    {trial + 1, 0}, dir / "batch.log");
    fs::create_directories(dir / "video");
    killed["video"] += runAndKillAt(withOut(video_args, dir / "video" / "aug.mp4"), dir / "video",
                                    {1, 2 * (trial + 1)}, dir / "video.log");
    checked += checkFinalFiles(dir / "augment") + checkFinalFiles(dir / "batch") +
               checkFinalFiles(dir / "video");
  }
  for (const auto& [command, count] : killed) {
    std::printf("%s: killed at %d of 4 points\n", command.c_str(), count);
    EXPECT_GE(count, 2) << command << " ended before its kill points";
  }
  EXPECT_GE(checked, 4 * 6) << "the earlier run's files under final names, at least";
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
  ASSERT_EQ(runAugscope({"augment", testing_common::examplePath("draped_engine").string(), "-n",
                         "3", "--seed", "1", "--out", run.string()})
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
    expectOneLineDiskError(
        runAugscope({"augment", testing_common::examplePath("draped_engine").string(), "-n", "3",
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
