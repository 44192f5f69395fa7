// `augscope fit-rope` output drawn: a fitted recording augments, renders and evaluates like a
// bundled one, and --figure draws the fit.
#include <gtest/gtest.h>

#include "cli/fit_rope_fixture.h"

namespace {

namespace fs = std::filesystem;
using namespace fit_rope_cli;
using testing_common::runAugscope;
using testing_common::testCacheDir;

// A fitted recording is a recording: augment, render and evaluate take it as they take a bundled
// one.
TEST_F(FitRopeCommand, FitsAugmentsRendersAndEvaluates) {
  const fs::path raw = writeRaw(bundled("draped_engine"), dir_ / "raw");
  const fs::path one = dir_ / "one" / "draped_engine.json";
  const auto f =
      runAugscope({"fit-rope", raw.string(), "--out", one.string(), "--cache", testCacheDir()});
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const fs::path run = dir_ / "run";
  const auto a = runAugscope({"augment", one.string(), "-n", "2", "--seed", "1", "--cache",
                              testCacheDir(), "--out", run.string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto r = runAugscope({"render", run.string(), "--size", "320x240", "--cache",
                              testCacheDir(), "--out", (dir_ / "step.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(fs::file_size(dir_ / "step.png"), 1000u);
  const auto v = runAugscope({"evaluate", run.string(), "--bootstrap", "50", "--cache",
                              testCacheDir(), "--out", (dir_ / "eval").string()});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_FALSE(testing_common::filesIn(dir_ / "eval").empty());
}

TEST_F(FitRopeCommand, DrawsTheFigure) {
  const fs::path raw = writeRaw(bundled("hanging_free"), dir_ / "raw");
  const fs::path png = dir_ / "fit.png";
  const auto r = runAugscope({"fit-rope", raw.string(), "--out", (dir_ / "fit.json").string(),
                              "--figure", png.string(), "--cache", testCacheDir()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(fs::file_size(png), 10000u);
}

}  // namespace
