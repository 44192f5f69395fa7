// `augscope evaluate`: the comparison table per method from real runs (optimize and gaussian of
// two bundled recordings), byte-identical outputs (numbers and pixels) for a fixed seed, and one
// line with exit code 2 and no output for runs of another scene (evaluate_input_test.cpp has the
// bad input refused before anything is drawn).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/run_command.h"
#include "common/scene_copy.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

using testing_common::testCacheDir;

// Pixels of `image` within `rect` whose colour is `rgb` up to lighting: chromaticity (each
// channel's share of the sum) within 0.06 of rgb's, and not too dark to tell.
int pixelsOfColour(const cv::Mat& image, const cv::Rect& rect, const cv::Vec3i& rgb) {
  const double sum = rgb[0] + rgb[1] + rgb[2];
  int n = 0;
  for (int v = rect.y; v < rect.y + rect.height; ++v) {
    for (int u = rect.x; u < rect.x + rect.width; ++u) {
      const cv::Vec3b bgr = image.at<cv::Vec3b>(v, u);
      const double total = bgr[0] + bgr[1] + bgr[2];
      if (total < 90) continue;
      n += std::abs(bgr[2] / total - rgb[0] / sum) < 0.06 &&
           std::abs(bgr[1] / total - rgb[1] / sum) < 0.06 &&
           std::abs(bgr[0] / total - rgb[2] / sum) < 0.06;
    }
  }
  return n;
}

// The methods' colours of viz/evaluation_figures.cpp, 8-bit.
const cv::Vec3i kGaussian{217, 115, 26}, kContact{191, 38, 140};

class EvaluateCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = testing_common::freshDir("evaluate");
    for (const char* method : {"optimize", "gaussian"}) {
      for (const char* name : {"draped_engine"}) {
        const auto r = runAugscope({"augment", testing_common::examplePath(name).string(), "-n",
                                    "6", "--seed", "2", "--method", method, "--no-trace", "--cache",
                                    testCacheDir(), "--out", (root_ / method / name).string()});
        ASSERT_EQ(r.exit_code, 0) << r.err;
      }
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static testing_common::CommandResult evaluate(const fs::path& out,
                                                std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"evaluate",
                                     (root_ / "optimize").string(),
                                     (root_ / "gaussian").string(),
                                     "--cache",
                                     testCacheDir(),
                                     "--bootstrap",
                                     "200",
                                     "--out",
                                     out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return runAugscope(args);
  }

  static fs::path root_;
};
fs::path EvaluateCommand::root_;

TEST_F(EvaluateCommand, WritesTheTablePerMethodAndItsFigures) {
  const auto r = evaluate(root_ / "eval", {"--include-rejected"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| none |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| gaussian |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| contact |"), std::string::npos) << r.out;  // optimize, default solver
  const auto j = nlohmann::json::parse(slurp(root_ / "eval/evaluation.json"));
  ASSERT_EQ(j["methods"].size(), 3u);
  EXPECT_EQ(j["methods"][0]["method"], "none");
  EXPECT_EQ(j["methods"][0]["total"], 1);
  EXPECT_EQ(j["methods"][1]["total"], 6);
  EXPECT_EQ(j["methods"][1]["used"], 6);  // --include-rejected
  // The originals are the floor; the Gaussian baseline is not.
  EXPECT_LT(j["methods"][0]["metrics"]["resim_mean"]["value"].get<double>(), 1e-6);
  EXPECT_GT(j["methods"][1]["metrics"]["resim_mean"]["value"].get<double>(), 0.01);
  // Only optimize moves the examples rigidly (the contact solver along the directions the
  // example's contacts leave free: here mostly y).
  EXPECT_EQ(j["methods"][1]["metrics"]["spread_tx"]["value"].get<double>(), 0.0);
  const auto& spread = j["methods"][2]["metrics"];
  EXPECT_GT(std::max(spread["spread_tx"]["value"].get<double>(),
                     spread["spread_ty"]["value"].get<double>()),
            0.01);
  for (const char* f : {"evaluation.csv", "examples.csv"})
    EXPECT_GT(fs::file_size(root_ / "eval" / f), 100u) << f;
  // The histogram: one panel per method, stacked in the table's order, each method's bars in its
  // colour and in its own panel only.
  const cv::Mat histogram = cv::imread((root_ / "eval/resim_histogram.png").string());
  ASSERT_FALSE(histogram.empty());
  const int third = histogram.rows / 3;
  const cv::Rect none_panel(0, 0, histogram.cols, third),
      gaussian_panel(0, third, histogram.cols, third),
      contact_panel(0, 2 * third, histogram.cols, histogram.rows - 2 * third);
  EXPECT_GT(pixelsOfColour(histogram, gaussian_panel, kGaussian), 500);
  EXPECT_GT(pixelsOfColour(histogram, contact_panel, kContact), 500);
  EXPECT_EQ(pixelsOfColour(histogram, none_panel, kGaussian) +
                pixelsOfColour(histogram, none_panel, kContact) +
                pixelsOfColour(histogram, contact_panel, kGaussian) +
                pixelsOfColour(histogram, gaussian_panel, kContact),
            0);
  // The map: panels none, gaussian (first row), contact (second row, left), each with its
  // method's ropes over the originals.
  const cv::Mat map = cv::imread((root_ / "eval/map.png").string());
  ASSERT_FALSE(map.empty());
  const cv::Rect top_right(map.cols / 2, 0, map.cols / 2, map.rows / 2),
      bottom_left(0, map.rows / 2, map.cols / 2, map.rows / 2),
      top_left(0, 0, map.cols / 2, map.rows / 2);
  const int gaussian_ropes = pixelsOfColour(map, top_right, kGaussian),
            contact_ropes = pixelsOfColour(map, bottom_left, kContact);
  std::printf("map: %d gaussian and %d contact rope pixels in their panels\n", gaussian_ropes,
              contact_ropes);
  EXPECT_GT(gaussian_ropes, 1000);
  EXPECT_GT(contact_ropes, 1000);
  EXPECT_LT(pixelsOfColour(map, top_left, kGaussian) + pixelsOfColour(map, top_left, kContact) +
                pixelsOfColour(map, top_right, kContact) +
                pixelsOfColour(map, bottom_left, kGaussian),
            100);
  // 1 header + 1 original + 12 augmentations.
  const std::string examples = slurp(root_ / "eval/examples.csv");
  EXPECT_EQ(std::count(examples.begin(), examples.end(), '\n'), 14);
  // worst.txt: lines that render and inspect take as they are.
  const std::string worst = slurp(root_ / "eval/worst.txt");
  ASSERT_FALSE(worst.empty());
  const std::string first = worst.substr(0, worst.find('\n'));
  const std::string run = first.substr(0, first.find(" --aug "));
  const std::string aug = first.substr(first.find(" --aug ") + 7);
  const auto inspect = runAugscope({"inspect", run, "--aug", aug, "--cache", testCacheDir()});
  ASSERT_EQ(inspect.exit_code, 0) << inspect.err;
  EXPECT_NE(inspect.out.find("1 of 6 augmentations selected"), std::string::npos) << inspect.out;
}

TEST_F(EvaluateCommand, IsDeterministicForAFixedSeed) {
  ASSERT_EQ(evaluate(root_ / "a", {"--seed", "5", "-j", "1"}).exit_code, 0);
  ASSERT_EQ(evaluate(root_ / "b", {"--seed", "5", "-j", "2"}).exit_code, 0);
  ASSERT_EQ(evaluate(root_ / "c", {"--seed", "6"}).exit_code, 0);
  for (const char* f : {"evaluation.json", "evaluation.csv", "examples.csv", "worst.txt",
                        "resim_histogram.png", "map.png"})
    EXPECT_EQ(slurp(root_ / "a" / f), slurp(root_ / "b" / f)) << f;
  EXPECT_NE(slurp(root_ / "a/evaluation.json"), slurp(root_ / "c/evaluation.json"));
}

TEST_F(EvaluateCommand, RejectsRunsOfAnotherScene) {
  // The bundled scene under another name (its paths absolute, so it loads from elsewhere).
  const fs::path scene_dir = root_ / "other_scene";
  const fs::path copy = testing_common::writeSceneCopy(
      scene_dir, [](nlohmann::json& scene) { scene["name"] = "engine_bay_copy"; });
  const auto made =
      runAugscope({"augment", (sourceDir() / "assets/examples/hanging_free.json").string(), "-n",
                   "2", "--scene", copy.string(), "--no-trace", "--cache", testCacheDir(), "--out",
                   (scene_dir / "run").string()});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const fs::path out = root_ / "mixed";
  const auto r =
      runAugscope({"evaluate", (root_ / "optimize").string(), (scene_dir / "run").string(),
                   "--cache", testCacheDir(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("evaluate compares runs of one scene"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
