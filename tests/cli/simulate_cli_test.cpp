// `augscope simulate` on scripts whose states the robot cannot take: one line naming the script,
// the state and why (unreachable, or reachable only through the environment), exit code 2, and no
// output folder. A script that can be recorded is written, so the refusals are of the states.
#include <gtest/gtest.h>

#include <fstream>

#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::sourceDir;

// A script over the bundled engine: the rope carried from above the engine to the last waypoint.
fs::path writeScript(const fs::path& dir, const std::string& name, const std::string& last) {
  const fs::path file = dir / (name + ".json");
  std::ofstream(file) << R"({"name": ")" << name
                      << R"(", "category": "hanging", "description": "test", "scene": ")"
                      << (sourceDir() / "scenes/engine_bay.json").string()
                      << R"(", "seed": 2, "jitter": 0.0,
  "rope": [[-0.25, 0.8, 0.70], [0.0, 0.8, 0.50], [0.25, 0.8, 0.70]],
  "waypoints": [{"left": [-0.10, 0.80, 0.60], "right": [0.10, 0.80, 0.60]}, )"
                      << last << "]}";
  return file;
}

TEST(SimulateCommand, StatesTheRobotCannotTakeAreNamed) {
  const fs::path dir = testing_common::freshDir("simulate_cli");
  struct Case {
    std::string name, last, message;
  };
  const std::vector<Case> cases = {
      // The hands 4 cm above the engine top: the wrist has to go into the engine.
      {"on_engine", R"({"left": [-0.05, 0.80, 0.36], "right": [0.05, 0.80, 0.36]})",
       "on_engine.json: state 2: no collision-free IK in 8 starts: robot left_link_7 inside "
       "engine"},
      // 80 cm behind the engine: out of the arms' reach.
      {"far_away", R"({"left": [-0.10, 1.6, 0.60], "right": [0.10, 1.6, 0.60]})",
       "far_away.json: state 2: IK failed"},
  };
  for (const Case& c : cases) {
    const fs::path out = dir / ("out_" + c.name);
    const auto r =
        runAugscope({"simulate", writeScript(dir, c.name, c.last).string(), "--out", out.string()});
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  // The same script with the hands 15 cm higher is recorded.
  const fs::path out = dir / "out_fine";
  const auto fine =
      runAugscope({"simulate",
                   writeScript(dir, "above_engine",
                               R"({"left": [-0.05, 0.80, 0.50], "right": [0.05, 0.80, 0.50]})")
                       .string(),
                   "--out", out.string()});
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_TRUE(fs::exists(out / "above_engine.json"));
  fs::remove_all(dir);
}

}  // namespace
