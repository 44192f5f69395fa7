// Old runs still draw as they did: a version 1 run (every trace step evaluated inline in
// augmentations.json; tests/data/runs/v1_on_platform, written by augscope at d4bd8d1) and a
// version 2 run of the same example and seed (trace.bin, replayed on reading) give the same
// figures, pixel for pixel, at every layout and step tried.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "augment/augmentation_io.h"
#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::sourceDir;
using testing_common::testCacheDir;

class TraceFormats : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = testing_common::freshDir("trace_formats");
    const auto r = runAugscope(
        {"augment", (sourceDir() / "assets/examples/on_platform.json").string(), "-n", "1",
         "--seed", "5", "--cache", testCacheDir(), "--out", (root_ / "v2").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static fs::path v1() { return sourceDir() / "tests/data/runs/v1_on_platform"; }
  static cv::Mat render(const fs::path& run, const std::string& name,
                        std::vector<std::string> args) {
    const fs::path out = root_ / (name + ".png");
    args.insert(args.begin(),
                {"render", run.string(), "--cache", testCacheDir(), "--out", out.string()});
    const auto r = runAugscope(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return cv::imread(out.string(), cv::IMREAD_UNCHANGED);
  }
  static bool samePixels(const cv::Mat& a, const cv::Mat& b) {
    return !a.empty() && a.size == b.size && a.type() == b.type() &&
           cv::norm(a, b, cv::NORM_INF) == 0;
  }
  static fs::path root_;
};
fs::path TraceFormats::root_;

TEST_F(TraceFormats, BothVersionsReadToTheSameResults) {
  const augment::AugmentationRun a = augment::loadAugmentations(v1() / "augmentations.json");
  const augment::AugmentationRun b = augment::loadAugmentations(root_ / "v2/augmentations.json");
  EXPECT_FALSE(a.compact_trace);
  EXPECT_TRUE(b.compact_trace);
  ASSERT_EQ(a.augmentations.size(), 1u);
  ASSERT_EQ(b.augmentations.size(), 1u);
  EXPECT_EQ(a.augmentations[0].status, b.augmentations[0].status);
  EXPECT_EQ(a.augmentations[0].seed, b.augmentations[0].seed);
  for (int id = 0; id < augment::kObjectiveCount; ++id)
    EXPECT_EQ(a.augmentations[0].final_costs[id].cost, b.augmentations[0].final_costs[id].cost);
  EXPECT_EQ(a.augmentations[0].trace.steps.size(), b.augmentations[0].trace.steps.size());
  EXPECT_GE(b.augmentations[0].trace.steps.size(), 10u);
}

TEST_F(TraceFormats, BothVersionsDrawTheSamePixels) {
  const std::vector<std::vector<std::string>> figures = {
      {"--layout", "objectives", "--step", "3"},
      {"--layout", "objectives", "--step", "peak"},
      {"--layout", "step", "--step", "last", "--contacts"},
      {"--layout", "progress"},
  };
  int index = 0;
  cv::Mat previous;
  for (const std::vector<std::string>& args : figures) {
    std::string shown;
    for (const std::string& a : args) shown += a + " ";
    SCOPED_TRACE(shown);
    const std::string name = "figure" + std::to_string(index++);
    const cv::Mat old_run = render(v1(), name + "_v1", args);
    const cv::Mat new_run = render(root_ / "v2", name + "_v2", args);
    EXPECT_TRUE(samePixels(old_run, new_run));
    // Control: the figures are of something; another step draws other pixels.
    EXPECT_FALSE(samePixels(new_run, previous));
    previous = new_run;
  }
  std::vector<std::string> other = figures[0];
  other[3] = "4";
  EXPECT_FALSE(samePixels(render(root_ / "v2", "step4", other), render(v1(), "step3", figures[0])));
}

}  // namespace
