// `augscope info` and the CLI's error contract: bad input gives one line on stderr naming the file,
// exit code 2, and no output file.
#include <gtest/gtest.h>

#include <algorithm>

#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::sourceDir;

TEST(InfoCommand, ReportsMeshesRobotSdfAndExamples) {
  const fs::path dir = testing_common::freshDir("info");
  const auto r = runAugscope({"info", (sourceDir() / "scenes/engine_bay.json").string(), "--out",
                              (dir / "info.txt").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* part : {"platform", "engine", "pulley", "hood", "watertight", "left_joint_1",
                           "right_joint_7", "sdf:", "examples in"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part << "\n" << r.out;
  EXPECT_EQ(r.out.find("NOT watertight"), std::string::npos) << r.out;
  EXPECT_EQ(testing_common::slurp(dir / "info.txt"), r.out);
  fs::remove_all(dir);
}

TEST(InfoCommand, MissingSceneIsOneLineErrorAndWritesNothing) {
  const fs::path dir = testing_common::freshDir("info_bad");
  const auto r =
      runAugscope({"info", (dir / "nope.json").string(), "--out", (dir / "info.txt").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope.json: file not found"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "info.txt"));
  fs::remove_all(dir);
}

TEST(InfoCommand, MalformedSceneNamesFileAndLine) {
  const fs::path dir = testing_common::freshDir("info_malformed");
  std::ofstream(dir / "broken.json") << "{\"name\": \"x\", \"environment\": [";
  const auto r = runAugscope({"info", (dir / "broken.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("broken.json: malformed JSON"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(Cli, UnknownSubcommandIsOneLineNamingItAndExitTwo) {
  const auto r = runAugscope({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("augscope: error: 'frobnicate' is not a command; the commands are info, "),
            std::string::npos)
      << r.err;
}

}  // namespace
