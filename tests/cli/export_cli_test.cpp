// `augscope export` end to end: runs of two bundled recordings (one by the Gaussian baseline, so it
// has rejections) go to HDF5 and back to recordings; every value comes back to the last bit, every
// record matches the run, the split keeps each example's demos together, and exported demos can be
// augmented again. Bad input (mixed scenes, an existing output, a file that is not HDF5, a full
// disk) exits 2 with one line naming the file and leaves nothing under the final name.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "common/expect_refused.h"
#include "common/run_command.h"
#include "common/scene_copy.h"
#include "pipeline/hdf5_dataset.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::sourceDir;

void augmentInto(const fs::path& recording, const fs::path& out,
                 const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"augment",
                                   recording.string(),
                                   "-n",
                                   "6",
                                   "--no-trace",
                                   "--cache",
                                   testing_common::testCacheDir(),
                                   "--out",
                                   out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = runAugscope(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

// Bit-for-bit equality of two examples' states and actions (== on doubles, no tolerance).
void expectSameValues(const augment::Example& a, const augment::Example& b,
                      const std::string& what) {
  ASSERT_EQ(a.states.size(), b.states.size()) << what;
  ASSERT_EQ(a.actions.size(), b.actions.size()) << what;
  EXPECT_EQ(a.joint_names, b.joint_names) << what;
  EXPECT_EQ(a.label, b.label) << what;
  for (size_t s = 0; s < a.states.size(); ++s) {
    ASSERT_EQ(a.states[s].rope.size(), b.states[s].rope.size()) << what;
    for (size_t k = 0; k < a.states[s].rope.size(); ++k) {
      EXPECT_TRUE(a.states[s].rope[k] == b.states[s].rope[k]) << what << " state " << s;
    }
    for (int g = 0; g < 2; ++g) {
      EXPECT_TRUE(a.states[s].grippers[g] == b.states[s].grippers[g]) << what;
    }
    EXPECT_EQ(a.states[s].joints, b.states[s].joints) << what << " state " << s;
  }
  for (size_t i = 0; i < a.actions.size(); ++i) {
    for (int g = 0; g < 2; ++g) EXPECT_TRUE(a.actions[i].grippers[g] == b.actions[i].grippers[g]);
  }
}

class ExportCommand : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing_common::freshDir("export"));
    // The Gaussian baseline in contact: rejections, quickly (also under the sanitizers).
    augmentInto(testing_common::examplePath("draped_engine"), *dir_ / "runs" / "draped",
                {"--method", "gaussian", "--no-resim"});
    augmentInto(testing_common::examplePath("hanging_free"), *dir_ / "runs" / "hanging");
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* ExportCommand::dir_ = nullptr;

TEST_F(ExportCommand, RoundTripKeepsEveryValueAndEveryRecord) {
  const fs::path file = *dir_ / "all.hdf5";
  const auto r = runAugscope({"export", (*dir_ / "runs").string(), "--include-rejected", "--out",
                              file.string(), "--valid-fraction", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const pipeline::Dataset dataset = pipeline::readHdf5Dataset(file);
  const augment::AugmentationRun draped =
      augment::loadAugmentations(*dir_ / "runs/draped/augmentations.json");
  const augment::AugmentationRun hanging =
      augment::loadAugmentations(*dir_ / "runs/hanging/augmentations.json");
  // Sorted batch order: draped (original + 6), then hanging (original + 6).
  ASSERT_EQ(dataset.demos.size(), 14u);
  const int accepted = draped.accepted() + hanging.accepted();
  EXPECT_EQ(dataset.masks.at("accepted").size(), static_cast<size_t>(accepted));
  EXPECT_EQ(dataset.masks.at("rejected").size(), static_cast<size_t>(12 - accepted));
  EXPECT_EQ(dataset.masks.at("original"), (std::vector<int>{0, 7}));
  EXPECT_LT(draped.accepted(), 6) << "the Gaussian draped run should have rejections";
  EXPECT_NE(r.out.find("14 demos"), std::string::npos) << r.out;

  int compared = 0;
  for (const auto* run : {&draped, &hanging}) {
    const int base = run == &draped ? 0 : 7;
    const pipeline::Demo& original = dataset.demos[base];
    EXPECT_TRUE(original.original());
    expectSameValues(original.example, augment::loadExample(run->source), "original");
    for (int i = 0; i < 6; ++i) {
      const augment::AugmentationResult& a = run->augmentations[i];
      const pipeline::Demo& d = dataset.demos[base + 1 + i];
      expectSameValues(d.example, a.augmented, "augmentation " + std::to_string(i));
      EXPECT_EQ(d.augmentation_index, a.index);
      EXPECT_EQ(d.attempt, a.attempt);
      EXPECT_EQ(d.seed, a.seed);
      EXPECT_EQ(d.status, augment::statusName(a.status));
      EXPECT_EQ(d.reasons, a.accepted() ? std::vector<std::string>{} : a.reasons);
      EXPECT_TRUE(d.transform == a.final.worldMatrix(run->centroid));
      EXPECT_EQ(d.resim_error.has_value(), a.check.resim_ran);
      EXPECT_EQ(d.example_name, run->example_name);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 12);

  // The split is by example: each example's demos are all train or all valid, both non-empty.
  std::map<std::string, std::set<std::string>> split_of;
  for (const char* key : {"train", "valid"}) {
    ASSERT_FALSE(dataset.masks.at(key).empty()) << key;
    for (int i : dataset.masks.at(key)) split_of[dataset.demos[i].example_name].insert(key);
  }
  EXPECT_EQ(split_of.size(), 2u);
  for (const auto& [name, keys] : split_of) EXPECT_EQ(keys.size(), 1u) << name;

  // Back to recordings: the same values, a scene that resolves, and augmentable again.
  const fs::path recordings = *dir_ / "recordings";
  const auto back = runAugscope(
      {"export", file.string(), "--format", "recordings", "--out", recordings.string()});
  ASSERT_EQ(back.exit_code, 0) << back.err;
  for (size_t i = 0; i < dataset.demos.size(); ++i) {
    const fs::path demo = recordings / (pipeline::demoName(static_cast<int>(i)) + ".json");
    const augment::Example e = augment::loadExample(demo);
    expectSameValues(e, dataset.demos[i].example, demo.string());
    EXPECT_TRUE(
        fs::equivalent(augment::scenePathOf(e, demo), sourceDir() / "scenes/engine_bay.json"));
  }
  ASSERT_FALSE(dataset.masks.at("accepted").empty());
  const std::string accepted_demo =
      pipeline::demoName(dataset.masks.at("accepted").back()) + ".json";
  const auto again =
      runAugscope({"augment", (recordings / accepted_demo).string(), "-n", "1", "--no-trace",
                   "--cache", testing_common::testCacheDir(), "--out", (*dir_ / "again").string()});
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

TEST_F(ExportCommand, AcceptedOnlyByDefaultAndSameBytesForTheSameSeed) {
  const fs::path a = *dir_ / "a.hdf5", b = *dir_ / "b.hdf5";
  for (const fs::path& out : {a, b}) {
    // A second apart: a modification time in the file would show as different bytes.
    if (out == b) std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    const auto r = runAugscope({"export", (*dir_ / "runs/draped").string(),
                                (*dir_ / "runs/hanging").string(), "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(testing_common::slurp(a), testing_common::slurp(b));
  const pipeline::Dataset dataset = pipeline::readHdf5Dataset(a);
  EXPECT_TRUE(dataset.masks.at("rejected").empty());
  for (const pipeline::Demo& d : dataset.demos) EXPECT_NE(d.status, "rejected");
  EXPECT_EQ(dataset.masks.at("accepted").size() + 2, dataset.demos.size());
}

// The raw float32 bytes of a demo's per-sample arrays (obs and next_obs: rope, grippers, joints;
// actions, rewards, dones), as docs/datasets.md counts them.
size_t rawFloat32Bytes(const pipeline::Demo& d) {
  const size_t n = d.example.actions.size();
  const size_t p = d.example.states.front().rope.size(), j = d.example.joint_names.size();
  return 4 * (2 * n * (3 * p + 6 + j) + 6 * n + 2 * n);
}

TEST_F(ExportCommand, DemosOfSeventeenSamplesStayWithinOneAndAHalfTimesTheirRawSize) {
  // The bundled draped-over-engine script with 8 steps between its waypoints: 17 actions.
  nlohmann::json script = nlohmann::json::parse(
      testing_common::slurp(sourceDir() / "assets/examples/scripts/draped_engine.json"));
  const nlohmann::json waypoints = script.at("waypoints");
  nlohmann::json dense = nlohmann::json::array();
  for (size_t w = 0; w + 1 < waypoints.size(); ++w) {
    for (int k = 0; k < 8; ++k) {
      const double t = k / 8.0;
      nlohmann::json step;
      for (const char* side : {"left", "right"}) {
        for (int c = 0; c < 3; ++c) {
          step[side].push_back((1 - t) * waypoints[w][side][c].get<double>() +
                               t * waypoints[w + 1][side][c].get<double>());
        }
      }
      dense.push_back(step);
    }
  }
  dense.push_back(waypoints.back());
  script["waypoints"] = dense;
  script["name"] = "draped_engine_long";
  script["scene"] = (sourceDir() / "scenes/engine_bay.json").string();
  const fs::path dir = *dir_ / "long";
  fs::create_directories(dir);
  std::ofstream(dir / "script.json") << script.dump();
  auto r = runAugscope({"simulate", (dir / "script.json").string(), "--cache",
                        testing_common::testCacheDir(), "--out", (dir / "rec").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runAugscope({"augment", (dir / "rec/draped_engine_long.json").string(), "-n", "25",
                   "--no-trace", "--no-resim", "--cache", testing_common::testCacheDir(), "--out",
                   (dir / "run").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runAugscope({"export", (dir / "run").string(), "--include-rejected", "--out",
                   (dir / "long.hdf5").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const pipeline::Dataset dataset = pipeline::readHdf5Dataset(dir / "long.hdf5");
  ASSERT_EQ(dataset.demos.size(), 26u);  // the original and 25 augmentations
  size_t raw = 0;
  for (const pipeline::Demo& d : dataset.demos) {
    EXPECT_EQ(d.example.actions.size(), 17u);
    raw += rawFloat32Bytes(d);
  }
  const double ratio = static_cast<double>(fs::file_size(dir / "long.hdf5")) / raw;
  std::printf("17-sample demos: %zu bytes of raw float32, file %.2fx\n", raw, ratio);
  EXPECT_LE(ratio, 1.5);
}

TEST_F(ExportCommand, OddCharactersInPathsAreStoredExactly) {
  const fs::path odd = *dir_ / "odd ä 'q' \"x\"";
  fs::create_directories(odd);
  const fs::path recording = odd / "rope ü #1.json";
  fs::copy_file(testing_common::examplePath("hanging_free"), recording);
  const fs::path scene = sourceDir() / "scenes/engine_bay.json";
  augmentInto(recording, odd / "run", {"--scene", scene.string()});
  const fs::path file = odd / "data ß.hdf5";
  const auto r = runAugscope({"export", (odd / "run").string(), "--out", file.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const pipeline::Dataset dataset = pipeline::readHdf5Dataset(file);
  ASSERT_GE(dataset.demos.size(), 2u);
  for (const pipeline::Demo& d : dataset.demos) EXPECT_EQ(d.source, recording.string());
  EXPECT_EQ(dataset.demos[1].run, (odd / "run/augmentations.json").string());
}

TEST_F(ExportCommand, BadInputExits2WithOneLineAndNoFile) {
  // A run of another scene (a copy of the bay in another folder) mixed in.
  const fs::path other = *dir_ / "other";
  const fs::path scene = testing_common::writeSceneCopy(other, [](nlohmann::json&) {});
  augmentInto(testing_common::examplePath("hanging_free"), other / "run",
              {"--scene", scene.string()});
  const fs::path out = *dir_ / "mixed.hdf5";
  testing_common::expectRefused({"export", (*dir_ / "runs/hanging").string(),
                                 (other / "run").string(), "--out", out.string()},
                                "is a run of scene", out);
  // An existing output is kept without --force, replaced with it.
  const fs::path existing = *dir_ / "existing.hdf5";
  { std::ofstream(existing) << "keep me"; }
  const auto kept =
      runAugscope({"export", (*dir_ / "runs/hanging").string(), "--out", existing.string()});
  EXPECT_EQ(kept.exit_code, 2);
  EXPECT_NE(kept.err.find("exists; pass --force"), std::string::npos) << kept.err;
  EXPECT_EQ(testing_common::slurp(existing), "keep me");
  const auto forced = runAugscope(
      {"export", (*dir_ / "runs/hanging").string(), "--out", existing.string(), "--force"});
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_NO_THROW(pipeline::readHdf5Dataset(existing));
  // Not an HDF5 file, and a missing one, for the way back.
  const fs::path text = *dir_ / "not.hdf5";
  { std::ofstream(text) << "plain text"; }
  const fs::path back = *dir_ / "back";
  testing_common::expectRefused(
      {"export", text.string(), "--format", "recordings", "--out", back.string()},
      "not.hdf5: is not an HDF5 file", back);
  testing_common::expectRefused({"export", (*dir_ / "missing.hdf5").string(), "--format",
                                 "recordings", "--out", back.string()},
                                "missing.hdf5: does not exist", back);
  testing_common::expectRefused(
      {"export", (*dir_ / "runs").string(), "--format", "parquet", "--out", back.string()},
      "--format is 'parquet'", back);
  // A full disk, made by a file-size limit (SIGXFSZ ignored, so writes fail with EFBIG): once when
  // the file is created, once when it is written at close.
  for (const char* limit_kb : {"32", "96"}) {
    const fs::path full = *dir_ / "full.hdf5";
    const auto r = testing_common::runProgram(
        "/bin/bash", {"-c", std::string("trap '' XFSZ; ulimit -f ") + limit_kb + "; exec \"$@\"",
                      "bash", testing_common::augscopeBinary().string(), "export",
                      (*dir_ / "runs").string(), "--include-rejected", "--out", full.string()});
    EXPECT_EQ(r.exit_code, 2) << limit_kb << ": " << r.err;
    EXPECT_EQ(testing_common::lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("full.hdf5: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(full));
  }
  // No temporary file is left beside the outputs.
  for (const auto& e : fs::directory_iterator(*dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

}  // namespace
