// augmentation_io: augmentations.json written and read back loses nothing a renderer needs
// (transforms, costs, trace steps, contributions), aug_NNN.json exist exactly for accepted ones,
// trace.csv has one row per step, and malformed files are rejected with the key path.
#include "augment/augmentation_io.h"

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
  const AugmentationRun back = loadAugmentations(dir_ / "augmentations.json");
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
    // Transforms travel as tangents: Exp(Log(R)) is R up to rounding.
    EXPECT_LT(distance(b.final, a.final), 1e-14);
    EXPECT_LT(distance(b.target, a.target), 1e-14);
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
      EXPECT_EQ(t.update, s.update);
      EXPECT_EQ(t.step_size, s.step_size);
      EXPECT_EQ(t.objectives[kOccupancyObjective].gradient,
                s.objectives[kOccupancyObjective].gradient);
      ASSERT_EQ(t.contributions.size(), s.contributions.size());
      for (size_t c = 0; c < s.contributions.size(); ++c) {
        EXPECT_EQ(t.contributions[c].point, s.contributions[c].point);
        EXPECT_EQ(t.contributions[c].kind, s.contributions[c].kind);
        // Stored in single precision (the display vectors are the bulk of the file).
        EXPECT_LT((t.contributions[c].vector - s.contributions[c].vector).norm(),
                  1e-7 * std::max(1.0, s.contributions[c].vector.norm()));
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
  nlohmann::json j = augmentationsToJson(run_, dir_);
  j["augmentations"][1]["trace"][0]["contributions"] = {{0, "sideways", 1, 2, 3}};
  try {
    augmentationsFromJson(j, "augmentations.json");
    FAIL() << "accepted an unknown contribution kind";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("augmentations[1].trace[0].contributions[0][1]"),
              std::string::npos)
        << e.what();
  }
  j = augmentationsToJson(run_, dir_);
  j["format"] = "something.else";
  EXPECT_THROW(augmentationsFromJson(j, "augmentations.json"), core::InputError);
}

}  // namespace
}  // namespace augment
