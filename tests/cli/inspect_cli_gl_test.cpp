// `augscope inspect`: the table lists the selected augmentations with their reasons, filters and
// sorts as asked, reads batch folders, and --report writes an index whose every link and image
// exists; bad options exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>

#include "augment/augmentation_io.h"
#include "common/run_command.h"
#include "render/image_io.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

using testing_common::testCacheDir;

class InspectCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = testing_common::freshDir("inspect_cli");
    // A batch folder of two runs, by the paper's solver: it leaves rejections to inspect (the
    // contact solver accepts all of these).
    for (const char* name : {"draped_engine", "hanging_free"}) {
      const auto r = runAugscope(
          {"augment", (sourceDir() / "assets/examples" / (std::string(name) + ".json")).string(),
           "-n", "5", "--seed", "3", "--solver", "paper", "--cache", testCacheDir(), "--out",
           (root_ / "batch" / name).string()});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static testing_common::CommandResult inspect(std::vector<std::string> args) {
    args.insert(args.begin(), {"inspect", (root_ / "batch").string(), "--cache", testCacheDir()});
    return runAugscope(args);
  }
  static augment::AugmentationRun run(const std::string& name) {
    return augment::loadAugmentations(root_ / "batch" / name / "augmentations.json");
  }
  static fs::path root_;
};
fs::path InspectCommand::root_;

// The data rows of the table: lines starting with an example name.
std::vector<std::string> rows(const std::string& out) {
  std::vector<std::string> lines;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("draped_engine", 0) == 0 || line.rfind("hanging_free", 0) == 0) {
      lines.push_back(line);
    }
  }
  return lines;
}

TEST_F(InspectCommand, ListsEveryAugmentationOfABatch) {
  const auto r = inspect({});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(rows(r.out).size(), 10u) << r.out;
  EXPECT_NE(r.out.find("10 of 10 augmentations selected from 2 run(s)"), std::string::npos);
  // Every rejected augmentation's first reason is printed on its row.
  for (const augment::AugmentationResult& a : run("draped_engine").augmentations) {
    if (!a.accepted()) {
      EXPECT_NE(r.out.find(a.reasons.front()), std::string::npos);
    }
  }
}

TEST_F(InspectCommand, FiltersAndSorts) {
  int rejected = 0, occupancy = 0;
  for (const char* name : {"draped_engine", "hanging_free"}) {
    for (const augment::AugmentationResult& a : run(name).augmentations) {
      rejected += !a.accepted();
      for (const std::string& reason : a.reasons) {
        if (reason.find("occupancy") != std::string::npos) {
          ++occupancy;
          break;
        }
      }
    }
  }
  const auto only = inspect({"--only", "rejected"});
  ASSERT_EQ(only.exit_code, 0) << only.err;
  EXPECT_EQ(static_cast<int>(rows(only.out).size()), rejected);
  for (const std::string& row : rows(only.out)) EXPECT_NE(row.find("rejected"), std::string::npos);
  const auto reason = inspect({"--reason", "occupancy"});
  EXPECT_EQ(static_cast<int>(rows(reason.out).size()), occupancy);

  // Sorted by the occupancy column (the 8th), highest first.
  const auto sorted = inspect({"--sort", "occupancy"});
  std::vector<double> values;
  for (const std::string& row : rows(sorted.out)) {
    std::istringstream in(row);
    std::string field;
    for (int i = 0; i < 8; ++i) in >> field;
    values.push_back(std::stod(field));
  }
  ASSERT_EQ(values.size(), 10u);
  EXPECT_TRUE(std::is_sorted(values.rbegin(), values.rend())) << sorted.out;
  EXPECT_EQ(rows(inspect({"--max", "3"}).out).size(), 3u);
}

TEST_F(InspectCommand, ReportLinksExistingFigures) {
  const fs::path report = root_ / "report";
  const auto r = inspect(
      {"--only", "rejected", "--max", "2", "--size", "320x180", "--report", report.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = slurp(report / "index.html");
  const std::regex link("(href|src)=\"([^\"]+)\"");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator();
       ++it) {
    EXPECT_TRUE(fs::exists(report / (*it)[2].str())) << (*it)[2];
    ++links;
  }
  const int selected = static_cast<int>(rows(r.out).size());
  ASSERT_GT(selected, 0) << "the run has no rejected augmentation to report";
  EXPECT_EQ(links, 4 * selected);  // final and peak, each a link and a thumbnail
  // The figures are objectives layouts with their provenance.
  for (const auto& entry : fs::directory_iterator(report)) {
    const std::string name = entry.path().filename().string();
    if (name.find("_peak.png") == std::string::npos) continue;
    EXPECT_EQ(render::readPngText(entry.path()).at("layout"), "objectives");
  }
}

TEST_F(InspectCommand, BadOptionsExitTwoWithOneLineNamingThem) {
  fs::create_directories(root_ / "empty");
  const std::vector<std::pair<testing_common::CommandResult, std::string>> cases = {
      {inspect({"--sort", "colour"}), "--sort is 'colour', expected index, status,"},
      {inspect({"--only", "some"}), "--only is 'some', expected all, accepted or rejected"},
      {runAugscope({"inspect", (root_ / "nothing").string()}), "nothing: does not exist"},
      {runAugscope({"inspect", (root_ / "empty").string()}), "holds no augmentations.json"}};
  for (const auto& [r, message] : cases) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("augscope: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
}

}  // namespace
