// Options CLI11 rejects are bad input like any other: one line naming the problem, exit code 2,
// no output. A negative --seed is refused by every command that takes one (it used to wrap to
// 2^64 - 1 and run).
#include <gtest/gtest.h>

#include "common/expect_refused.h"
#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::expectRefused;
using testing_common::sourceDir;

TEST(BadOptions, NegativeSeedIsRefusedByEveryCommand) {
  const fs::path dir = testing_common::freshDir("bad_seed");
  const fs::path out = dir / "out";
  const std::string example = (sourceDir() / "assets/examples/hanging_free.json").string();
  const std::string examples = (sourceDir() / "assets/examples").string();
  const std::string scene = (sourceDir() / "scenes/engine_bay.json").string();
  const std::vector<std::vector<std::string>> commands = {
      {"augment", example, "--out", out.string()},
      {"batch", examples, "--out", out.string()},
      {"evaluate", dir.string(), "--out", out.string()},
      {"export", dir.string(), "--out", out.string()},
      {"learn-valid", "--scene", scene, "--out", out.string()}};
  for (std::vector<std::string> args : commands) {
    args.insert(args.end(), {"--seed", "-1"});
    expectRefused(args, "--seed: must be a whole number ≥ 0, got -1", out);
  }
  fs::remove_all(dir);
}

TEST(BadOptions, UnknownOptionAndUnconvertibleValueAreOneLine) {
  const fs::path out = testing_common::freshDir("bad_option") / "out";
  const std::string example = (sourceDir() / "assets/examples/hanging_free.json").string();
  expectRefused({"augment", example, "--bogus", "--out", out.string()},
                "augscope: error: The following argument was not expected: --bogus", out);
  expectRefused({"augment", example, "-n", "abc", "--out", out.string()},
                "augscope: error: Could not convert: --count = abc", out);
  fs::remove_all(out.parent_path());
}

}  // namespace
