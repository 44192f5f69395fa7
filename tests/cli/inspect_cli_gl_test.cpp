// `augscope inspect`: the table lists the selected augmentations with their reasons, filters and
// sorts as asked, reads batch folders, and --report writes an index whose every link and image
// exists and whose rows open the web viewer at their worst objective's peak step; bad options
// exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <set>

#include "augment/augmentation_io.h"
#include "augment/objectives.h"
#include "common/run_command.h"
#include "export_web_browser.h"
#include "render/image_io.h"
#include "replayed_run.h"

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
      const auto r = runAugscope({"augment", testing_common::examplePath(name).string(), "-n", "5",
                                  "--seed", "3", "--solver", "paper", "--cache", testCacheDir(),
                                  "--out", (root_ / "batch" / name).string()});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static testing_common::CommandResult inspect(std::vector<std::string> args) {
    args.insert(args.begin(), {"inspect", (root_ / "batch").string(), "--cache", testCacheDir()});
    return runAugscope(args);
  }
  static augment::AugmentationRun run(const std::string& name) {
    return testing_common::replayedRun(root_ / "batch" / name);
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
    const std::string target = (*it)[2].str();
    EXPECT_TRUE(fs::exists(report / target.substr(0, target.find('#')))) << target;
    ++links;
  }
  const int selected = static_cast<int>(rows(r.out).size());
  ASSERT_GT(selected, 0) << "the run has no rejected augmentation to report";
  // Final and peak, each a link and a thumbnail; a web-viewer link per row, and one above.
  EXPECT_EQ(links, 5 * selected + 1);
  // The figures are objectives layouts with their provenance.
  for (const auto& entry : fs::directory_iterator(report)) {
    const std::string name = entry.path().filename().string();
    if (name.find("_peak.png") == std::string::npos) continue;
    EXPECT_EQ(render::readPngText(entry.path()).at("layout"), "objectives");
  }
}

// Each row's web-viewer link names its run, augmentation and the step where its worst objective
// (the highest final weighted cost of the descent's) peaked, recomputed here from the run file;
// opened in headless chromium, the page shows that run at that augmentation and step.
TEST_F(InspectCommand, ReportRowsOpenTheWebViewerAtTheirPeakStep) {
  if (!fs::exists(export_web::chromiumBinary())) {
    AUGSCOPE_SKIP_UNLESS_CI(export_web::chromiumBinary().string() + " not found");
  }
  const fs::path report = root_ / "report_web";
  const auto r = inspect({"--size", "320x180", "--aug", "1,3", "--report", report.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(report / "web/data.js"));
  const std::string html = slurp(report / "index.html");
  const std::regex row(
      "<tr><td>([a-z_]+)</td><td>(\\d+)</td>.*?step (\\d+) \\(([a-z_]+) peaked\\) <a "
      "class=\"web\" href=\"web/index.html#(run=(\\d+)&amp;aug=(\\d+)&amp;step=(\\d+))\">");
  int checked = 0;
  std::set<std::string> runs_seen;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), row); it != std::sregex_iterator();
       ++it) {
    const std::smatch& m = *it;
    const std::string example = m[1];
    const int index = std::stoi(m[2]);
    const augment::AugmentationRun run_file = run(example);
    int position = -1;
    for (size_t a = 0; a < run_file.augmentations.size(); ++a) {
      if (run_file.augmentations[a].index == index) position = static_cast<int>(a);
    }
    ASSERT_GE(position, 0) << example << " " << index;
    const augment::AugmentationResult& a = run_file.augmentations[position];
    int worst = -1;
    for (int id = 0; id < augment::kObjectiveCount; ++id) {
      if (!augment::kObjectiveInDescent[id]) continue;
      if (worst < 0 || a.final_costs[id].weighted > a.final_costs[worst].weighted) worst = id;
    }
    int peak = 0;
    for (size_t k = 0; k < a.trace.steps.size(); ++k) {
      if (a.trace.steps[k].objectives[worst].weighted >
          a.trace.steps[peak].objectives[worst].weighted) {
        peak = static_cast<int>(k);
      }
    }
    EXPECT_EQ(m[4].str(), augment::kObjectiveNames[worst]) << example << " " << index;
    EXPECT_EQ(std::stoi(m[3]), peak) << example << " " << index;
    EXPECT_EQ(std::stoi(m[8]), peak) << example << " " << index;
    EXPECT_EQ(std::stoi(m[7]), position) << example << " " << index;
    runs_seen.insert(example + " run " + m[6].str());

    // The page restores exactly that state, and shows that run's example.
    // Attribute values are HTML-escaped, in the report and in the page's serialized DOM.
    const auto unescaped = [](std::string s) {
      for (size_t at; (at = s.find("&amp;")) != std::string::npos;) s.replace(at, 5, "&");
      return s;
    };
    const std::string state = unescaped(m[5].str());
    const testing_common::CommandResult dom = export_web::chromium(
        "file://" + (report / "web/index.html").string() + "#" + state, {"--dump-dom"});
    std::smatch h;
    ASSERT_TRUE(std::regex_search(dom.out, h, std::regex("data-hash=\"#([^\"]+)\""))) << dom.err;
    EXPECT_EQ(unescaped(h[1].str()).rfind(state + "&", 0), 0u) << h[1] << " for " << state;
    EXPECT_NE(dom.out.find(example), std::string::npos) << example;
    ++checked;
  }
  // --aug 1,3 of the two runs: four rows, two runs with different run numbers.
  EXPECT_EQ(checked, 4);
  EXPECT_EQ(runs_seen.size(), 2u);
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
