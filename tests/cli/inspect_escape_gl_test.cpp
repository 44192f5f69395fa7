// The HTML report of `augscope inspect` shows user text (recording names, reasons) escaped, and its
// file names and links stay inside the report folder whatever the name: a recording named
// <script>&"' gives no raw markup, and every link names a file that exists (a figure, or the web
// viewer of web/).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

TEST(InspectReportEscaping, HostileRecordingNameIsEscapedAndLinksResolve) {
  const fs::path root = testing_common::freshDir("inspect_escape");
  nlohmann::json recording =
      nlohmann::json::parse(slurp(sourceDir() / "assets/examples/draped_engine.json"));
  const std::string hostile = "<script>alert(1)</script>&\"' ../x";
  recording["name"] = hostile;
  recording["scene"] = (sourceDir() / "scenes/engine_bay.json").string();
  const fs::path file = root / "hostile.json";
  std::ofstream(file) << recording.dump();
  const fs::path run = root / "run";
  auto r = runAugscope({"augment", file.string(), "-n", "2", "--seed", "1", "--cache",
                        AUGSCOPE_TEST_CACHE_PATH, "--out", run.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path report = root / "report";
  r = runAugscope({"inspect", run.string(), "--max", "1", "--size", "320x180", "--cache",
                   AUGSCOPE_TEST_CACHE_PATH, "--report", report.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = slurp(report / "index.html");
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("alert(1)</"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;&amp;&quot;&#39; ../x"),
            std::string::npos);
  // Every attribute value is quoted and free of quotes, and names a file in the report folder: a
  // figure, or the web viewer's page (with a state in its fragment).
  const std::regex link("(href|src)=\"([^\"<>]+)\"");
  int links = 0, web_links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator();
       ++it) {
    const std::string target = (*it)[2].str();
    const std::string linked = target.substr(0, target.find('#'));
    if (linked == "web/index.html") {
      EXPECT_EQ(target.find_first_of("<>\"'"), std::string::npos) << target;
      ++web_links;
    } else {
      EXPECT_EQ(target.find('/'), std::string::npos) << target;
    }
    EXPECT_TRUE(fs::is_regular_file(report / linked)) << target;
    ++links;
  }
  // Final and peak figure, each a link and a thumbnail; the web viewer above and in the row.
  EXPECT_EQ(links, 6);
  EXPECT_EQ(web_links, 2);
  for (const auto& entry : fs::directory_iterator(root)) {
    EXPECT_NE(entry.path().filename(), "x") << "a name made a path outside the report";
  }
  fs::remove_all(root);
}

}  // namespace
