// augmentation_io: augmentations.json and trace.bin written and read back lose nothing a renderer
// needs (transforms, costs, trace steps, and the contributions replayed from them, to the bit),
// aug_NNN.json exist exactly for accepted ones, trace.csv has one row per step, and malformed
// files are rejected with the key path.
#include "augment/augmentation_io.h"

#include "augment/trace_replay.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/run_command.h"
#include "common/synthetic_scene.h"
#include "core/input_error.h"

namespace augment {
namespace {

namespace fs = std::filesystem;

class AugmentationIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sdf_ = testing_common::syntheticSdf();
    scene_ = testing_common::syntheticScene();
    scene_.file = testing_common::freshDir("io_scene") / "synthetic.json";
    problem_ = std::make_unique<AugmentationProblem>(scene_, sdf_, nullptr,
                                                     testing_common::syntheticExample());
    AugmentSettings settings;
    settings.count = 4;
    settings.seed = 21;
    run_.source = "synthetic_drape.json";
    run_.scene = scene_.file;
    run_.example_name = problem_->original.name;
    run_.settings = runSettings(scene_, settings);
    run_.layout = problem_->moved.layout;
    run_.centroid = problem_->moved.centroid;
    run_.augmentations = augmentExample(*problem_, settings);
    dir_ = testing_common::freshDir("io") / "out";
  }
  void TearDown() override {
    fs::remove_all(dir_.parent_path());
    fs::remove_all(scene_.file.parent_path());
  }
  SignedDistanceField sdf_;
  Scene scene_;
  std::unique_ptr<AugmentationProblem> problem_;
  AugmentationRun run_;
  fs::path dir_;
};

TEST_F(AugmentationIoTest, RoundTripKeepsEverythingARendererNeeds) {
  writeAugmentationOutputs(run_, dir_);
  AugmentationRun back = loadAugmentations(dir_ / "augmentations.json");
  ASSERT_TRUE(back.compact_trace);
  const TraceReplay replay(sceneWithRunSettings(scene_, back.settings), sdf_, problem_->moved,
                           nullptr);
  for (AugmentationResult& r : back.augmentations)
    replayTrace(replay, r, dir_ / "augmentations.json");
  EXPECT_EQ(back.example_name, run_.example_name);
  EXPECT_EQ(back.settings.augment.seed, 21u);
  EXPECT_EQ(back.layout.size(), run_.layout.size());
  EXPECT_EQ(back.centroid, run_.centroid);
  ASSERT_EQ(back.augmentations.size(), run_.augmentations.size());
  for (size_t i = 0; i < run_.augmentations.size(); ++i) {
    const AugmentationResult& a = run_.augmentations[i];
    const AugmentationResult& b = back.augmentations[i];
    EXPECT_EQ(b.status, a.status);
    EXPECT_EQ(b.reasons, a.reasons);
    EXPECT_EQ(b.seed, a.seed);
    // trace.bin keeps the transforms' every bit.
    EXPECT_EQ(b.final.R, a.final.R);
    EXPECT_EQ(b.final.t, a.final.t);
    EXPECT_EQ(b.target.R, a.target.R);
    EXPECT_EQ(b.target.t, a.target.t);
    for (int id = 0; id < kObjectiveCount; ++id) {
      EXPECT_EQ(b.final_costs[id].cost, a.final_costs[id].cost)
          << "JSON doubles round-trip exactly";
    }
    EXPECT_EQ(b.augmented.states[1].rope[7], a.augmented.states[1].rope[7]);
    ASSERT_EQ(b.trace.steps.size(), a.trace.steps.size());
    for (size_t k = 0; k < a.trace.steps.size(); ++k) {
      const TraceStep& s = a.trace.steps[k];
      const TraceStep& t = b.trace.steps[k];
      EXPECT_EQ(t.phase, s.phase);
      EXPECT_EQ(t.iteration, s.iteration);
      EXPECT_EQ(t.step_size, s.step_size);
      EXPECT_EQ(t.X.R, s.X.R);
      EXPECT_EQ(t.objectives[kOccupancyObjective].gradient,
                s.objectives[kOccupancyObjective].gradient);
      ASSERT_EQ(t.contributions.size(), s.contributions.size());
      for (size_t c = 0; c < s.contributions.size(); ++c) {
        EXPECT_EQ(t.contributions[c].point, s.contributions[c].point);
        EXPECT_EQ(t.contributions[c].kind, s.contributions[c].kind);
        EXPECT_EQ(t.contributions[c].vector, s.contributions[c].vector) << "replayed exactly";
      }
    }
    EXPECT_EQ(fs::exists(dir_ / recordingFileName(a.index)), a.accepted());
  }
}

TEST_F(AugmentationIoTest, RecordingsResolveTheirSceneFromTheOutputFolder) {
  writeAugmentationOutputs(run_, dir_);
  for (const AugmentationResult& a : run_.augmentations) {
    if (!a.accepted()) continue;
    const fs::path file = dir_ / recordingFileName(a.index);
    const Example ex = loadExample(file);
    EXPECT_EQ(fs::weakly_canonical(scenePathOf(ex, file)), fs::weakly_canonical(scene_.file));
  }
}

TEST_F(AugmentationIoTest, TraceCsvHasOneRowPerStepAndStaleRecordingsGo) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "aug_999.json") << "{}";
  std::ofstream(dir_ / "notes.json") << "{}";
  writeAugmentationOutputs(run_, dir_);
  EXPECT_FALSE(fs::exists(dir_ / "aug_999.json")) << "from an earlier run";
  EXPECT_TRUE(fs::exists(dir_ / "notes.json")) << "not ours";
  size_t steps = 0;
  for (const AugmentationResult& a : run_.augmentations) steps += a.trace.steps.size();
  const std::string csv = testing_common::slurp(dir_ / "trace.csv");
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), steps + 1);
  EXPECT_EQ(csv.rfind("aug,attempt,step,outer,inner,phase,target,bbox,valid,occupancy,", 0), 0u);
}

TEST_F(AugmentationIoTest, MalformedFilesNameTheKeyPath) {
  writeAugmentationOutputs(run_, dir_);
  const fs::path file = dir_ / "augmentations.json";
  nlohmann::json j = augmentationsToJson(run_, dir_);
  j["augmentations"][1]["trace_steps"] = 3;
  try {
    augmentationsFromJson(j, file);
    FAIL() << "accepted a step count that trace.bin does not have";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trace.bin: has "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("steps for augmentation 1, augmentations.json says 3"),
              std::string::npos)
        << e.what();
  }
  j = augmentationsToJson(run_, dir_);
  j["version"] = 3;
  try {
    augmentationsFromJson(j, file);
    FAIL() << "accepted a newer version";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version is 3, expected 1 or 2"), std::string::npos)
        << e.what();
  }
  fs::remove(dir_ / "trace.bin");
  try {
    loadAugmentations(file);
    FAIL() << "read a version 2 run without its trace.bin";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("trace.bin: does not exist or cannot be read", 0), 0u)
        << e.what();
  }
  j = augmentationsToJson(run_, dir_);
  j["format"] = "something.else";
  EXPECT_THROW(augmentationsFromJson(j, "augmentations.json"), core::InputError);
}

}  // namespace
}  // namespace augment
