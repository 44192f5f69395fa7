// `augscope export-web` end to end, in a real browser (Debian's chromium-headless-shell, software
// WebGL): the exported folder loads from file:// without errors and draws the scene; the arrow
// toggles show and hide their group; the steps' contact marks arrive after the first frame and draw
// when shown; the URL hash restores the same view; a name with markup in
// it reaches the page as text; bad input exits 2 with one line and
// leaves no folder (export_web_gl_test.cpp compares the page with
// `augscope render`). Under CI=true a missing chromium fails the tests instead of skipping them.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "cli/export_web_browser.h"
#include "common/image_difference.h"
#include "viz/contact_marks.h"

namespace {

namespace fs = std::filesystem;
using testing_common::CommandResult;
using testing_common::countColor;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;
using testing_common::testCacheDir;
using namespace export_web;

TEST_F(ExportWeb, WritesAPortableFolder) {
  const std::vector<std::string> files = testing_common::filesIn(root_ / "web");
  EXPECT_EQ(files,
            (std::vector<std::string>{"OrbitControls.js", "app.js", "boot.js", "contacts.js",
                                      "data.js", "index.html", "style.css", "three.min.js"}));
  const std::string html = slurp(root_ / "web/index.html");
  // Nothing from the network: every script and style is a file beside the page.
  EXPECT_EQ(html.find("http"), std::string::npos);
  const std::regex link("(src|href)=\"([^\"]+)\"");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator();
       ++it, ++links) {
    EXPECT_TRUE(fs::is_regular_file(root_ / "web" / (*it)[2].str())) << (*it)[2].str();
  }
  EXPECT_EQ(links, 6);  // contacts.js is loaded by app.js
}

// The bytes a script's base64 string decodes to: the text between the first pair of quotes after
// `key`.
size_t base64Bytes(const std::string& script, const std::string& key) {
  const size_t at = script.find(key);
  const size_t open = script.find('"', at + key.size());
  const size_t close = script.find('"', open + 1);
  if (at == std::string::npos || open == std::string::npos || close == std::string::npos) return 0;
  const std::string text = script.substr(open + 1, close - open - 1);
  const size_t padding = text.size() - text.find_last_not_of('=') - 1;
  return text.size() / 4 * 3 - padding;
}

// Every array reference of the header, with the path of keys to it.
void arrayRefs(const nlohmann::json& j, const std::string& path,
               std::vector<std::pair<std::string, nlohmann::json>>& out) {
  if (j.is_object() && j.contains("type") && j.contains("offset") && j.contains("count")) {
    out.emplace_back(path, j);
    return;
  }
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) arrayRefs(value, path + "/" + key, out);
  } else if (j.is_array()) {
    for (const auto& value : j) arrayRefs(value, path + "/[]", out);
  }
}

TEST_F(ExportWeb, EveryArrayLiesInItsBufferAndOnlyStepContactsAreDeferred) {
  const std::string data = slurp(root_ / "web/data.js");
  const std::string contacts = slurp(root_ / "web/contacts.js");
  const size_t header_at = data.find("{\"header\": ") + 11;
  const size_t header_end = data.find(",\n\"binary\": ");
  ASSERT_LT(header_at, header_end);
  const nlohmann::json header =
      nlohmann::json::parse(data.substr(header_at, header_end - header_at));
  EXPECT_EQ(header.at("version"), 2);
  const size_t sizes[2] = {base64Bytes(data, "\"binary\": "),
                           base64Bytes(contacts, "AUGSCOPE_DEFERRED = ")};
  ASSERT_GT(sizes[0], 0u);
  ASSERT_GT(sizes[1], 0u);
  std::vector<std::pair<std::string, nlohmann::json>> refs;
  arrayRefs(header, "", refs);
  const std::map<std::string, size_t> element{{"f32", 4}, {"u32", 4}, {"u16", 2}, {"u8", 1}};
  int deferred = 0;
  size_t ends[2] = {0, 0};
  for (const auto& [path, ref] : refs) {
    const int buffer = ref.value("buffer", 0);
    ASSERT_TRUE(buffer == 0 || buffer == 1) << path;
    const size_t end =
        ref.at("offset").get<size_t>() + ref.at("count").get<size_t>() * element.at(ref.at("type"));
    EXPECT_LE(end, sizes[buffer]) << path;
    EXPECT_EQ(ref.at("offset").get<size_t>() % 4, 0u) << path;
    ends[buffer] = std::max(ends[buffer], end);
    // Deferred: exactly the contact arrays of a trace's steps.
    const bool step_contact =
        path.find("/augmentations/[]/steps/marks/contact_") != std::string::npos;
    EXPECT_EQ(buffer == 1, step_contact) << path;
    deferred += buffer == 1;
  }
  // 3 augmentations × 4 contact arrays; each buffer is used to its end (up to alignment).
  EXPECT_EQ(deferred, 3 * 4);
  for (int b = 0; b < 2; ++b) EXPECT_LE(sizes[b] - ends[b], 3u) << "buffer " << b;
}

TEST_F(ExportWeb, PageLoadsWithoutErrorsAndDrawsTheScene) {
  const CommandResult dom = chromium(page("aug=0&step=3"), {"--dump-dom"});
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  // The page's error box (every error event and console.error) stays empty.
  EXPECT_NE(dom.out.find("<pre id=\"errors\"></pre>"), std::string::npos)
      << dom.out.substr(dom.out.find("id=\"errors\""), 400);
  EXPECT_EQ(dom.err.find("Uncaught"), std::string::npos) << dom.err;
  std::smatch ms;
  ASSERT_TRUE(std::regex_search(dom.out, ms, std::regex("data-first-frame-ms=\"([0-9.]+)\"")))
      << "no first frame";
  std::printf("first frame after %s ms\n", ms[1].str().c_str());
  EXPECT_NE(dom.out.find("step 3/"), std::string::npos);
  EXPECT_NE(dom.out.find("draped"), std::string::npos);  // the example's name in the title

  const cv::Mat image = screenshot("aug=0&step=3", "loads");
  ASSERT_EQ(image.size(), cv::Size(kWidth, kHeight));
  // Not blank: the scene's colours cover a good part of the white background, the rope is there.
  int drawn = 0;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const cv::Vec3b p = image.at<cv::Vec3b>(v, u);
      drawn += p[0] < 235 || p[1] < 235 || p[2] < 235;
    }
  }
  EXPECT_GT(drawn, kWidth * kHeight / 5);
  EXPECT_GT(cv::countNonZero(ropeMask(image)), 1000);
}

TEST_F(ExportWeb, ArrowToggleShowsAndHidesItsGroup) {
  // The step of aug 0 with the most occupancy attract contributions (lost contact: #d62728).
  const augment::AugmentationRun r = run();
  const auto& steps = r.augmentations.at(0).trace.steps;
  int best = 0, most = -1;
  for (size_t k = 0; k < steps.size(); ++k) {
    int n = 0;
    for (const auto& c : steps[k].contributions) n += c.kind == augment::ContributionKind::kAttract;
    if (n > most) {
      most = n;
      best = static_cast<int>(k);
    }
  }
  ASSERT_GE(most, 3) << "no step with occupancy arrows";
  const std::string at = "aug=0&step=" + std::to_string(best);
  const std::string others =
      "target,bbox,valid,delta_min_distance,robot,total,original,target_ghost,robot_model,"
      "workspace,contacts,penetrations&camera=engine&ui=0";
  const cv::Vec3i occupancy{0xd6, 0x27, 0x28}, total{0x11, 0x11, 0x11};
  const cv::Mat on = screenshot(at + "&hide=" + others, "arrows_on");
  const cv::Mat off = screenshot(at + "&hide=occupancy," + others, "arrows_off");
  std::printf("occupancy-red pixels: %d shown, %d hidden\n", countColor(on, occupancy),
              countColor(off, occupancy));
  EXPECT_GT(countColor(on, occupancy), 300);
  EXPECT_LT(countColor(off, occupancy), 20);
  // The rope is drawn the same either way; the total's black arrows are hidden in both.
  EXPECT_GT(cv::countNonZero(ropeMask(off)), 1000);
  EXPECT_LT(countColor(on, total, 8), 20);
}

// A number of the page's timings (data-timings: milliseconds from navigation start).
double timing(const std::string& dom, const std::string& key) {
  std::smatch m;
  const std::regex pattern("&quot;" + key + "&quot;:([0-9.]+)");
  return std::regex_search(dom, m, pattern) ? std::stod(m[1].str()) : -1;
}

TEST_F(ExportWeb, ContactMarksLoadAfterTheFirstFrameUnlessShown) {
  // Step 0 of aug 0 is the recording draped over the engine: its marks include top-face contacts.
  const std::string at =
      "aug=0&step=0&camera=engine&ui=0&hide=target,bbox,valid,occupancy,"
      "delta_min_distance,robot,total,original,target_ghost,robot_model,"
      "grippers,workspace,penetrations";
  const CommandResult hidden = chromium(page(at + ",contacts"), {"--dump-dom"});
  const CommandResult shown = chromium(page(at), {"--dump-dom"});
  ASSERT_EQ(hidden.exit_code, 0) << hidden.err;
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  for (const CommandResult* dom : {&hidden, &shown}) {
    EXPECT_NE(dom->out.find("<pre id=\"errors\"></pre>"), std::string::npos)
        << dom->out.substr(dom->out.find("id=\"errors\""), 400);
    EXPECT_GT(timing(dom->out, "contacts"), 0) << "contacts.js never loaded";
  }
  // Hidden: the first frame comes before contacts.js; shown: the page waits for it.
  EXPECT_LT(timing(hidden.out, "first_frame"), timing(hidden.out, "contacts"));
  EXPECT_GT(timing(shown.out, "first_frame"), timing(shown.out, "contacts"));
  const Eigen::Vector3f top = viz::supportColor(viz::Support::kTop);
  const cv::Vec3i yellow{static_cast<int>(std::lround(255 * top.x())),
                         static_cast<int>(std::lround(255 * top.y())),
                         static_cast<int>(std::lround(255 * top.z()))};
  const int with = countColor(screenshot(at, "contacts_on"), yellow);
  const int without = countColor(screenshot(at + ",contacts", "contacts_off"), yellow);
  std::printf("top-contact yellow pixels: %d shown, %d hidden\n", with, without);
  EXPECT_GT(with, 200);
  EXPECT_LT(without, 10);
}

TEST_F(ExportWeb, HashRestoresTheSameView) {
  // The page writes its whole state into the hash; loading that link draws the same pixels.
  const CommandResult dom = chromium(page("aug=2&step=7&hide=bbox&camera=front"), {"--dump-dom"});
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom.out, m, std::regex("data-hash=\"#([^\"]+)\"")));
  const std::string link = std::regex_replace(m[1].str(), std::regex("&amp;"), "&");
  EXPECT_EQ(link, "run=0&aug=2&step=7&hide=bbox&camera=front&robot=-1");
  const cv::Mat a = screenshot("aug=2&step=7&hide=bbox&camera=front", "hash_a");
  const cv::Mat b = screenshot(link, "hash_b");
  ASSERT_EQ(a.size(), b.size());
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  double worst = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  // Headless Chromium's software renderer is deterministic: byte for byte.
  EXPECT_EQ(worst, 0);
}

TEST(ExportWebEscaping, MarkupInANameReachesThePageAsText) {
  if (!fs::exists(chromiumBinary())) {
    AUGSCOPE_SKIP_UNLESS_CI(chromiumBinary().string() + " not found");
  }
  const fs::path root = testing_common::freshDir("export_web_escape");
  nlohmann::json recording =
      nlohmann::json::parse(slurp(sourceDir() / "assets/examples/draped_engine.json"));
  const std::string hostile =
      "</script><img src=x onerror=\"document.title='pwned'\">\"' <b>bold</b>";
  recording["name"] = hostile;
  recording["scene"] = (sourceDir() / "scenes/engine_bay.json").string();
  std::ofstream(root / "hostile.json") << recording.dump();
  auto r = runAugscope({"augment", (root / "hostile.json").string(), "-n", "1", "--seed", "1",
                        "--cache", testCacheDir(), "--out", (root / "run").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runAugscope({"export-web", (root / "run").string(), "--cache", testCacheDir(), "--out",
                   (root / "web").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(root / "web/data.js").find("</script"), std::string::npos);

  const CommandResult dom =
      chromium("file://" + (root / "web/index.html").string() + "#aug=0", {"--dump-dom"});
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  // The name is the title's text, escaped by the serializer, and made no element.
  EXPECT_NE(dom.out.find("<div id=\"title\">&lt;/script&gt;&lt;img src=x "
                         "onerror=\"document.title='pwned'\"&gt;\"' &lt;b&gt;bold&lt;/b&gt; "),
            std::string::npos)
      << dom.out.substr(0, 3000);
  EXPECT_EQ(dom.out.find("<img"), std::string::npos);
  EXPECT_EQ(dom.out.find("<b>"), std::string::npos);
  EXPECT_EQ(dom.out.find("pwned</title>"), std::string::npos);
  EXPECT_NE(dom.out.find("<pre id=\"errors\"></pre>"), std::string::npos);
  fs::remove_all(root);
}

TEST(ExportWebInput, MissingOrCorruptRunExits2WithOneLineAndNoFolder) {
  const fs::path root = testing_common::freshDir("export_web_bad");
  const fs::path out = root / "web";
  auto r = runAugscope({"export-web", (root / "nothing").string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(testing_common::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("nothing"), std::string::npos) << r.err;
  fs::create_directories(root / "corrupt");
  std::ofstream(root / "corrupt/augmentations.json") << "{\"format\": \"augscope.augmentations\", ";
  r = runAugscope({"export-web", (root / "corrupt").string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(testing_common::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("augmentations.json"), std::string::npos) << r.err;
  // Nothing written: no output folder, no stage left beside it.
  EXPECT_EQ(testing_common::filesIn(root), (std::vector<std::string>{"corrupt"}));
  fs::remove_all(root);
}

}  // namespace
