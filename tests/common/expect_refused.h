// The bad-input rule as a test expectation: one line on stderr naming the problem, exit code 2 and
// no output folder.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "common/run_command.h"

namespace testing_common {

inline void expectRefused(const std::vector<std::string>& args, const std::string& message,
                          const std::filesystem::path& out) {
  const CommandResult r = runAugscope(args);
  EXPECT_EQ(r.exit_code, 2) << message;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << message;
}

// `augscope merge SHARDS... --out OUT` refused with `message`.
inline void expectMergeRefused(const std::vector<std::string>& shards, const std::string& message,
                               const std::filesystem::path& out) {
  std::vector<std::string> args{"merge"};
  args.insert(args.end(), shards.begin(), shards.end());
  args.insert(args.end(), {"--out", out.string()});
  expectRefused(args, message, out);
}

}  // namespace testing_common
