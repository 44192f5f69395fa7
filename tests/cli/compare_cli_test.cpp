// `augscope compare`: exit codes 0 (match), 1 (mismatch), 2 (bad input); the metrics on stdout; the
// diff image written only on a mismatch, through a temporary file, and never left half-written.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/run_command.h"
#include "render/image_io.h"

namespace {

namespace fs = std::filesystem;
using testing_common::filesIn;
using testing_common::runAugscope;

cv::Mat picture() {
  cv::Mat m(120, 160, CV_8UC3, cv::Scalar(70, 90, 110));
  cv::circle(m, cv::Point(60, 60), 35, cv::Scalar(30, 200, 230), cv::FILLED, cv::LINE_AA);
  cv::rectangle(m, cv::Rect(100, 20, 40, 70), cv::Scalar(200, 60, 40), cv::FILLED);
  return m;
}

class CompareCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_common::freshDir("compare_cli");
    ASSERT_TRUE(cv::imwrite(path("expected.png"), picture()));
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(CompareCli, IdenticalImagesExit0AndWriteNoDiff) {
  ASSERT_TRUE(cv::imwrite(path("actual.png"), picture()));
  const auto r = runAugscope({"compare", path("expected.png"), path("actual.png")});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* line :
       {"size: 160x120, compared on 3 channels\n",
        "pixels over threshold: 0 of 19200 (0%), allowed 0.1% (threshold 5, shift 0)\n",
        "max abs diff: 0\n", "rms: 0 (not checked)\n", "ssim: 1.00000 (not checked)\n",
        "result: match: 0 of 19200 pixels"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(filesIn(dir_), (std::vector<std::string>{"actual.png", "expected.png"}));
}

TEST_F(CompareCli, MismatchExits1AndWritesTheDiffBesideActual) {
  cv::Mat changed = picture();
  changed(cv::Rect(10, 90, 30, 20)).setTo(cv::Scalar(0, 0, 255));
  ASSERT_TRUE(cv::imwrite(path("actual.png"), changed));
  const auto r = runAugscope({"compare", path("expected.png"), path("actual.png")});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("pixels over threshold: 600 of 19200 (3.125%)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("result: MISMATCH"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("diff: " + path("actual-diff.png")), std::string::npos) << r.out;
  // Only the diff was added: no temporary file is left behind.
  EXPECT_EQ(filesIn(dir_),
            (std::vector<std::string>{"actual-diff.png", "actual.png", "expected.png"}));
  const cv::Mat diff = cv::imread(path("actual-diff.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(diff.type(), CV_8UC3);
  ASSERT_EQ(diff.size(), changed.size());
  cv::Mat magenta;
  cv::inRange(diff, cv::Scalar(255, 0, 255), cv::Scalar(255, 0, 255), magenta);
  EXPECT_EQ(cv::countNonZero(magenta), 600);
  EXPECT_EQ(cv::boundingRect(magenta), cv::Rect(10, 90, 30, 20));
  // The diff carries where it came from.
  const render::Provenance text = render::readPngText(path("actual-diff.png"));
  ASSERT_TRUE(text.count("augscope:result"));
  EXPECT_EQ(text.at("augscope:result").rfind("MISMATCH: 600 of 19200", 0), 0u);
}

TEST_F(CompareCli, ShiftAndToleranceOptions) {
  cv::Mat moved;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, 1, 0, 1, 0);
  cv::warpAffine(picture(), moved, M, picture().size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  ASSERT_TRUE(cv::imwrite(path("moved.png"), moved));
  const std::string diff = path("out/moved.diff.png");
  EXPECT_EQ(
      runAugscope({"compare", path("expected.png"), path("moved.png"), "--diff", diff}).exit_code,
      1);
  EXPECT_TRUE(fs::exists(diff));
  fs::remove(diff);
  const auto shifted = runAugscope(
      {"compare", path("expected.png"), path("moved.png"), "--shift", "1", "--diff", diff});
  EXPECT_EQ(shifted.exit_code, 0) << shifted.out;
  EXPECT_FALSE(fs::exists(diff));
  // Tolerances that fail on their own: RMS and SSIM, with every pixel allowed to differ.
  const auto strict = runAugscope({"compare", path("expected.png"), path("moved.png"), "--shift",
                                   "1", "--max-fraction", "1", "--max-rms", "0.5", "--min-ssim",
                                   "0.999", "--diff", diff});
  EXPECT_EQ(strict.exit_code, 1) << strict.out;
  EXPECT_NE(strict.out.find("failed: RMS"), std::string::npos) << strict.out;
  EXPECT_NE(strict.out.find(", SSIM 0."), std::string::npos) << strict.out;
  EXPECT_NE(strict.out.find("(min 0.99900)"), std::string::npos) << strict.out;
  EXPECT_TRUE(fs::exists(diff));
  // A threshold above the largest difference accepts the moved picture without a shift.
  const auto loose =
      runAugscope({"compare", path("expected.png"), path("moved.png"), "--threshold", "255"});
  EXPECT_EQ(loose.exit_code, 0) << loose.out;
}

TEST_F(CompareCli, BadInputExits2WithOneLineAndWritesNothing) {
  ASSERT_TRUE(cv::imwrite(path("small.png"), cv::Mat(60, 80, CV_8UC3, cv::Scalar(1, 2, 3))));
  ASSERT_TRUE(cv::imwrite(path("grey.png"), cv::Mat(120, 160, CV_8UC1, cv::Scalar(9))));
  std::ofstream(dir_ / "corrupt.png") << "not an image";
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{path("expected.png"), path("missing.png")}, "missing.png: file not found"},
      {{path("missing.png"), path("expected.png")}, "missing.png: file not found"},
      {{path("expected.png"), path("corrupt.png")}, "corrupt.png: not a readable image"},
      {{path("expected.png"), path("small.png")},
       "image sizes differ: expected.png is 160x120, small.png is 80x60"},
      {{path("expected.png"), path("grey.png")}, "cannot compare a 3-channel image"},
      {{path("expected.png"), path("small.png"), "--shift", "2"}, "shift radius 2"},
      {{path("expected.png"), path("small.png"), "--threshold", "-1"}, "threshold -1"},
      {{path("expected.png"), path("small.png"), "--max-fraction", "2"}, "max fraction"},
      {{path("expected.png"), path("small.png"), "--threshold", "abc"},
       "--threshold: \"abc\" is not a number"},
      {{path("expected.png"), path("small.png"), "--shift", "0.5"},
       "--shift: \"0.5\" is not an integer"},
      {{path("expected.png"), path("small.png"), "--min-ssim", "1.5"}, "min SSIM 1.5"},
      {{path("expected.png"), path("small.png"), "--diff", path("expected.png")},
       "would overwrite an input image"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"compare"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = runAugscope(args);
    EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find("augscope: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.message << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out, "") << c.message;
  }
  EXPECT_EQ(filesIn(dir_),
            (std::vector<std::string>{"corrupt.png", "expected.png", "grey.png", "small.png"}));
}

TEST_F(CompareCli, UnwritableDiffIsAnErrorAndLeavesNoTemporaryFile) {
  cv::Mat changed = picture();
  changed(cv::Rect(0, 0, 40, 40)).setTo(cv::Scalar(255, 255, 255));
  ASSERT_TRUE(cv::imwrite(path("actual.png"), changed));
  fs::create_directories(dir_ / "taken.png");  // a folder where the diff should go
  const auto r = runAugscope(
      {"compare", path("expected.png"), path("actual.png"), "--diff", path("taken.png")});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("taken.png: cannot rename temporary file into place"), std::string::npos)
      << r.err;
  EXPECT_EQ(filesIn(dir_), (std::vector<std::string>{"actual.png", "expected.png", "taken.png"}));
  EXPECT_TRUE(fs::is_empty(dir_ / "taken.png"));
}

}  // namespace
