// `augscope render BATCH_DIR --out GALLERY_DIR [--shard I/N]`: a gallery holds, per run, the very
// bytes `render RUN --out FILE.png` writes for it; N gallery shards merged equal the unsharded
// gallery file for file; merge refuses shards of other settings, other kinds, missing or repeated
// ones, and bad gallery input exits 2 with one line and writes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "common/expect_refused.h"
#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::filesIn;
using testing_common::lineCount;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;
using testing_common::testCacheDir;

// A traced batch of every bundled recording (2 augmentations each), shared by the tests.
class GalleryRenderCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(testing_common::freshDir("gallery"));
    const auto r =
        runAugscope({"batch", (sourceDir() / "assets/examples").string(), "-n", "2", "--seed", "3",
                     "--cache", testCacheDir(), "--out", (*root_ / "batch").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  // render SOURCE --out OUT with the options every test shares (small panels: fast).
  static testing_common::CommandResult render(const fs::path& source, const fs::path& out,
                                              std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"render", source.string(), "--cache", testCacheDir(),
                                     "--size", "160x120",       "--aug",   "1",
                                     "--step", "middle",        "--out",   out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return runAugscope(args);
  }
  static std::vector<std::string> shards(int n, const std::string& tag,
                                         std::vector<std::string> odd_extra = {}) {
    std::vector<std::string> dirs;
    for (int i = 1; i <= n; ++i) {
      const fs::path dir = *root_ / (tag + std::to_string(i));
      std::vector<std::string> extra = {"--shard", std::to_string(i) + "/" + std::to_string(n)};
      if (i == n) extra.insert(extra.end(), odd_extra.begin(), odd_extra.end());
      const auto r = render(*root_ / "batch", dir, extra);
      EXPECT_EQ(r.exit_code, 0) << r.err;
      dirs.push_back(dir.string());
    }
    return dirs;
  }
  static fs::path* root_;
};
fs::path* GalleryRenderCommand::root_ = nullptr;

TEST_F(GalleryRenderCommand, HoldsEachRunsOneRunRender) {
  const fs::path gallery = *root_ / "gallery";
  const auto r = render(*root_ / "batch", gallery);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("9 figures of 9 runs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 scene(s) loaded"), std::string::npos) << r.out;
  const std::vector<std::string> files = filesIn(gallery);
  ASSERT_EQ(files.size(), 9u);  // one PNG per run, no manifest when unsharded
  for (const auto& run : fs::directory_iterator(*root_ / "batch")) {
    if (!fs::is_directory(run.path())) continue;
    const std::string name = run.path().filename().string();
    const fs::path single = *root_ / ("single_" + name + ".png");
    const auto one = render(run.path(), single);
    ASSERT_EQ(one.exit_code, 0) << one.err;
    ASSERT_TRUE(fs::exists(gallery / (name + ".png"))) << name;
    EXPECT_EQ(slurp(gallery / (name + ".png")), slurp(single)) << name;
  }
}

TEST_F(GalleryRenderCommand, MergedShardsEqualTheUnshardedGallery) {
  const fs::path gallery = *root_ / "unsharded";
  ASSERT_EQ(render(*root_ / "batch", gallery).exit_code, 0);
  for (int n : {2, 4}) {
    // (Appended, not "g" + to_string(n): GCC 12 -O2 warns -Wrestrict on that falsely.)
    std::string tag = "g";
    tag += std::to_string(n);
    tag += '_';
    std::vector<std::string> dirs = shards(n, tag);
    for (const std::string& d : dirs) {
      const nlohmann::json m = nlohmann::json::parse(slurp(fs::path(d) / "shard.json"));
      EXPECT_EQ(m.at("kind"), "render");
      EXPECT_EQ(m.at("run").at("files").size(), 9u);
    }
    std::reverse(dirs.begin(), dirs.end());
    const fs::path merged = *root_ / (tag + "merged");
    std::vector<std::string> args{"merge"};
    args.insert(args.end(), dirs.begin(), dirs.end());
    args.insert(args.end(), {"--out", merged.string()});
    const auto r = runAugscope(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_EQ(filesIn(merged), filesIn(gallery)) << "N = " << n;
    for (const std::string& f : filesIn(gallery))
      EXPECT_EQ(slurp(merged / f), slurp(gallery / f)) << f << ", N = " << n;
  }
}

TEST_F(GalleryRenderCommand, MergeRefusesShardsThatDoNotBelongTogether) {
  const std::vector<std::string> good = shards(2, "good_");
  const std::vector<std::string> odd = shards(2, "odd_", {"--samples", "4"});
  const fs::path batch_shard = *root_ / "batch_shard";
  const auto b =
      runAugscope({"batch", (sourceDir() / "assets/examples").string(), "-n", "1", "--no-trace",
                   "--cache", testCacheDir(), "--shard", "2/2", "--out", batch_shard.string()});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  struct Case {
    std::vector<std::string> shards;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{good[0], odd[1]}, "run.view is"},
      {{good[0], batch_shard.string()}, "shards of different kinds"},
      {{good[1]}, "shard(s) 1 of 2 are missing"},
      {{good[0], good[1], good[1]}, "given twice"},
  };
  for (const Case& c : cases)
    testing_common::expectMergeRefused(c.shards, c.message, *root_ / "refused");
}

TEST_F(GalleryRenderCommand, BadGalleryInputExitsTwoAndWritesNothing) {
  const fs::path batch = *root_ / "batch";
  struct Case {
    std::string out;
    std::vector<std::string> extra;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"g_depth", {"--depth", (*root_ / "d.tiff").string()}, "are for one run"},
      {"g_camera", {"--camera-json", (*root_ / "c.json").string()}, "are for one run"},
      {"g.png", {}, "holds 9 runs"},
      {"g_shard", {"--shard", "3/2"}, "--shard"},
      // Every run has augmentations 0 and 1 only: the message names the first run.
      {"g_aug", {"--aug", "7"}, "draped_engine: augmentations.json: has no augmentation 7"},
  };
  for (const Case& c : cases) {
    const fs::path out = *root_ / c.out;
    std::vector<std::string> args = {"render",       batch.string(), "--cache",
                                     testCacheDir(), "--out",        out.string()};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const auto r = runAugscope(args);
    EXPECT_EQ(r.exit_code, 2) << c.message;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.message;
  }
  // --shard writes a gallery: a .png --out of one run is refused too.
  const auto one =
      runAugscope({"render", (batch / "hanging_free").string(), "--cache", testCacheDir(),
                   "--shard", "1/2", "--out", (*root_ / "one.png").string()});
  EXPECT_EQ(one.exit_code, 2);
  EXPECT_NE(one.err.find("--out must be a folder"), std::string::npos) << one.err;
  EXPECT_FALSE(fs::exists(*root_ / "one.png"));
}

}  // namespace
