// `augscope batch --shard I/N` and `augscope merge`: N shards merged equal the single-machine batch
// file for file (byte for byte, augmentations.json apart from its "timing"), whatever N; merge
// rejects shards of different runs, missing or repeated shards with one line, exit 2 and no output.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "common/expect_refused.h"
#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::lineCount;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

// Every file under `dir`, as paths relative to it, sorted.
std::vector<fs::path> filesUnder(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir));
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The file's bytes; augmentations.json re-serialized without "timing" (wall-clock times are the
// only part two identical runs may differ in; the writer dumps compactly, so this is its bytes).
std::string comparable(const fs::path& file) {
  if (file.filename() != "augmentations.json") return slurp(file);
  nlohmann::json j = nlohmann::json::parse(slurp(file));
  j.erase("timing");
  return j.dump();
}

std::vector<std::string> batchArgs(const std::string& seed, const fs::path& out) {
  return {"batch",      (sourceDir() / "assets/examples").string(),
          "-n",         "2",
          "--seed",     seed,
          "--no-trace", "-j",
          "2",          "--out",
          out.string()};
}

class ShardedBatch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(testing_common::freshDir("shards"));
    const auto single = runAugscope(batchArgs("3", *root_ / "single"));
    ASSERT_EQ(single.exit_code, 0) << single.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  // Runs shards 1..N (seed `seed` for all but `odd_shard`, which gets `odd_seed`).
  static std::vector<std::string> runShards(int n, const std::string& tag, int odd_shard = 0,
                                            const std::string& odd_seed = "") {
    std::vector<std::string> dirs;
    for (int i = 1; i <= n; ++i) {
      const fs::path dir = *root_ / (tag + std::to_string(i));
      std::vector<std::string> args = batchArgs(i == odd_shard ? odd_seed : "3", dir);
      args.push_back("--shard");
      args.push_back(std::to_string(i) + "/" + std::to_string(n));
      const auto r = runAugscope(args);
      EXPECT_EQ(r.exit_code, 0) << r.err;
      EXPECT_NE(r.out.find(std::string("shard ") + args.back()), std::string::npos) << r.out;
      dirs.push_back(dir.string());
    }
    return dirs;
  }
  static fs::path* root_;
};
fs::path* ShardedBatch::root_ = nullptr;

TEST_F(ShardedBatch, MergedShardsEqualTheSingleMachineBatch) {
  for (int n : {2, 4, 12}) {  // 12 > the 9 recordings: some shards are empty
    // (Appended, not "n" + to_string(n): GCC 12 -O2 warns -Wrestrict on that falsely.)
    std::string tag = "n";
    tag += std::to_string(n);
    tag += '_';
    std::vector<std::string> dirs = runShards(n, tag);
    std::reverse(dirs.begin(), dirs.end());  // any order of arguments
    const fs::path merged = *root_ / (tag + "merged");
    std::vector<std::string> args{"merge"};
    args.insert(args.end(), dirs.begin(), dirs.end());
    args.insert(args.end(), {"--out", merged.string()});
    const auto r = runAugscope(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<fs::path> expected = filesUnder(*root_ / "single");
    ASSERT_EQ(filesUnder(merged), expected) << "N = " << n;
    ASSERT_GT(expected.size(), 9u * 2u) << "augmentations.json, trace.csv, some recordings";
    for (const fs::path& f : expected) {
      EXPECT_EQ(comparable(merged / f), comparable(*root_ / "single" / f)) << f << ", N = " << n;
    }
  }
}

TEST_F(ShardedBatch, ShardsTakeDisjointSubsetsCoveringTheFolder) {
  const std::vector<std::string> dirs = runShards(3, "cover_");
  std::vector<std::string> all;
  for (const std::string& dir : dirs) {
    const nlohmann::json manifest = nlohmann::json::parse(slurp(fs::path(dir) / "shard.json"));
    EXPECT_EQ(manifest.at("of"), 3);
    EXPECT_EQ(manifest.at("run").at("files").size(), 9u);
    EXPECT_EQ(manifest.at("examples").size(), 3u) << dir;  // every 3rd of 9
    for (const auto& name : manifest.at("examples")) all.push_back(name);
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(std::unique(all.begin(), all.end()), all.end()) << "an example in two shards";
  EXPECT_EQ(all.size(), 9u);
}

TEST_F(ShardedBatch, MergeRejectsShardsOfDifferentRunsAndWritesNothing) {
  const std::vector<std::string> good = runShards(2, "good_");
  const std::vector<std::string> odd = runShards(2, "odd_", 2, "4");
  struct Case {
    std::vector<std::string> shards;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{good[0], odd[1]}, "run.seed is 4"},
      {{good[0]}, "shard(s) 2 of 2 are missing"},
      {{good[0], good[0], good[1]}, "given twice"},
      {{good[0], (sourceDir() / "assets").string()}, "has no shard.json"},
  };
  for (const Case& c : cases)
    testing_common::expectMergeRefused(c.shards, c.message, *root_ / "rejected");
}

TEST(BatchShardOption, BadValuesExitTwoWithOneLine) {
  const fs::path out = testing_common::freshDir("bad_shard") / "out";
  for (const char* shard : {"0/3", "4/3", "1/0", "a/b", "2"}) {
    const auto r = runAugscope({"batch", (sourceDir() / "assets/examples").string(), "--shard",
                                shard, "--out", out.string()});
    EXPECT_EQ(r.exit_code, 2) << shard;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << shard;
  }
  fs::remove_all(out.parent_path());
}

}  // namespace
