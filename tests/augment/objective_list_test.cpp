// The objective list (augment/objective_list.h) is the one place an objective is registered. A
// normal build holds exactly the paper's five. A build with AUGSCOPE_TEST_OBJECTIVE (the sanitizer
// stage) adds the weight-0 probe (objectives/probe.h) through one line of the list, and the probe
// must then reach the scene's weights, the trace (in memory and replayed from trace.bin), the trace
// CSV and the gradient test, while every other number stays what the five give.
// tests/cli/objective_groups_test.cpp checks the figures' side (arrow groups, legend, tables).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "augment/augmentation_io.h"
#include "augment/json_reader.h"
#include "augment/objectives.h"
#include "augment/scene_fields.h"
#include "augment/trace_replay.h"
#include "common/run_command.h"
#include "common/synthetic_scene.h"

namespace augment {
namespace {

struct Expected {
  std::string name;
  double weight;
  bool in_descent;
  bool point_arrows;
};

std::vector<Expected> expectedObjectives() {
  std::vector<Expected> e = {{"target", 1.0, false, false},
                             {"bbox", 0.05, true, true},
                             {"valid", 1.0, true, false},
                             {"occupancy", 1.0, true, true},
                             {"delta_min_distance", 0.1, true, true}};
#ifdef AUGSCOPE_TEST_OBJECTIVE
  e.push_back({"probe", 0.0, true, false});
#endif
  return e;
}

TEST(ObjectiveList, HoldsThePapersObjectivesAndTheirWeights) {
  const std::vector<Expected> expected = expectedObjectives();
  ASSERT_EQ(static_cast<size_t>(kObjectiveCount), expected.size());
  for (int id = 0; id < kObjectiveCount; ++id) {
    EXPECT_EQ(kObjectiveNames[id], expected[id].name);
    EXPECT_EQ(objectiveId(expected[id].name), id);
    EXPECT_EQ(kDefaultWeights[id], expected[id].weight) << expected[id].name;
    EXPECT_EQ(kObjectiveInDescent[id], expected[id].in_descent) << expected[id].name;
    EXPECT_EQ(kObjectivePointArrows[id], expected[id].point_arrows) << expected[id].name;
  }
  std::vector<std::string> weight_keys;
  for (const Expected& e : expected) {
    if (e.in_descent) weight_keys.push_back(e.name);
  }
  EXPECT_EQ(weightNames(), weight_keys);
}

TEST(ObjectiveList, EveryObjectiveHasAGradientTest) {
  // The gradient test of objectives_test.cpp is instantiated over the list; find each instance in
  // this binary's registry.
  std::set<std::string> instances;
  const ::testing::UnitTest& unit = *::testing::UnitTest::GetInstance();
  for (int s = 0; s < unit.total_test_suite_count(); ++s) {
    const ::testing::TestSuite& suite = *unit.GetTestSuite(s);
    if (std::string(suite.name()) != "EveryObjective/ObjectiveGradientTest") continue;
    for (int t = 0; t < suite.total_test_count(); ++t)
      instances.insert(suite.GetTestInfo(t)->name());
  }
  EXPECT_EQ(instances.size(), static_cast<size_t>(kObjectiveCount));
  for (const Expected& e : expectedObjectives()) {
    EXPECT_TRUE(instances.count("MatchesCentralDifferences/" + e.name)) << e.name;
  }
}

TEST(ObjectiveList, EveryObjectiveIsInTheTraceAndTheRunFile) {
  const SignedDistanceField sdf = testing_common::syntheticSdf();
  Scene scene = testing_common::syntheticScene();
  scene.file = "synthetic.json";
  const AugmentationProblem problem(scene, sdf, nullptr, testing_common::syntheticExample());
  AugmentSettings settings;
  settings.count = 3;
  settings.seed = 4;
  AugmentationRun run;
  run.source = "synthetic_drape.json";
  run.scene = scene.file;
  run.example_name = problem.original.name;
  run.settings = runSettings(scene, settings);
  run.layout = problem.moved.layout;
  run.centroid = problem.moved.centroid;
  run.augmentations = augmentExample(problem, settings);

  const std::string last_name(kObjectiveNames[kObjectiveCount - 1]);
  const nlohmann::json j = augmentationsToJson(run, ".");
  const std::vector<std::string> names = j.at("objectives").get<std::vector<std::string>>();
  ASSERT_EQ(names.size(), static_cast<size_t>(kObjectiveCount));
  EXPECT_EQ(names.back(), last_name);
  EXPECT_TRUE(j.at("settings").at("weights").contains(last_name));

  // Written and replayed from trace.bin, the last objective is evaluated at every step.
  const std::filesystem::path dir = testing_common::freshDir("objective_list");
  writeAugmentationOutputs(run, dir);
  AugmentationRun back = loadAugmentations(dir / "augmentations.json");
  const TraceReplay replay(sceneWithRunSettings(scene, back.settings), sdf, problem.moved, nullptr);
  int steps = 0, moved_steps = 0;
  ASSERT_EQ(back.augmentations.size(), run.augmentations.size());
  for (size_t a = 0; a < run.augmentations.size(); ++a) {
    replayTrace(replay, back.augmentations[a], dir / "augmentations.json");
    const AugmentationResult& r = run.augmentations[a];
    ASSERT_EQ(back.augmentations[a].trace.steps.size(), r.trace.steps.size());
    for (size_t k = 0; k < r.trace.steps.size(); ++k) {
      const ObjectiveValue& v = r.trace.steps[k].objectives[kObjectiveCount - 1];
      const ObjectiveValue& w =
          back.augmentations[a].trace.steps[k].objectives[kObjectiveCount - 1];
      EXPECT_EQ(w.cost, v.cost);
      EXPECT_EQ(w.weighted, v.weighted);
      EXPECT_EQ(w.gradient, v.gradient);
      ++steps;
      moved_steps += v.cost > 0;
    }
  }
  // The rope moves in every augmentation, so each objective is seen at work, not only present.
  EXPECT_GE(steps, 30);
  EXPECT_GE(moved_steps, steps / 2);
  const std::string csv = traceCsv(run);
  EXPECT_NE(csv.substr(0, csv.find('\n')).find("," + last_name), std::string::npos);

  // A run written before the last objective was added (its name and numbers removed) still
  // reads: that objective's final cost is 0 and its weight the default; the rest is unchanged.
  // Its replay evaluates the new objective too, and checks only the recorded ones.
  nlohmann::json older = j;
  older["objectives"].erase(older["objectives"].size() - 1);
  older["settings"]["weights"].erase(last_name);
  for (nlohmann::json& a : older["augmentations"]) {
    for (const char* key : {"costs", "weighted_costs"}) a[key].erase(last_name);
  }
  AugmentationRun old = augmentationsFromJson(older, dir / "augmentations.json");
  EXPECT_FALSE(old.recorded[kObjectiveCount - 1]);
  EXPECT_EQ(old.settings.weights[kObjectiveCount - 1], kDefaultWeights[kObjectiveCount - 1]);
  TraceReplay old_replay(sceneWithRunSettings(scene, old.settings), sdf, problem.moved, nullptr);
  old_replay.checked = old.recorded;
  ASSERT_EQ(old.augmentations.size(), run.augmentations.size());
  for (size_t a = 0; a < run.augmentations.size(); ++a) {
    const AugmentationResult& r = run.augmentations[a];
    AugmentationResult& b = old.augmentations[a];
    EXPECT_NO_THROW(replayTrace(old_replay, b, dir / "augmentations.json"));
    EXPECT_EQ(b.final_costs[kObjectiveCount - 1].cost, 0.0);
    EXPECT_EQ(b.final_costs[kObjectiveCount - 2].cost, r.final_costs[kObjectiveCount - 2].cost);
    ASSERT_EQ(b.trace.steps.size(), r.trace.steps.size());
    for (size_t k = 0; k < r.trace.steps.size(); ++k) {
      EXPECT_EQ(b.trace.steps[k].objectives[0].cost, r.trace.steps[k].objectives[0].cost);
    }
  }

  // A version 1 run (every step inline) of the same kind, with the last objective removed, reads
  // that objective's trace numbers as 0 too.
  const std::filesystem::path v1 =
      testing_common::sourceDir() / "tests/data/runs/v1_on_platform/augmentations.json";
  nlohmann::json first = readJsonFile(v1);
  first["objectives"].erase(first["objectives"].size() - 1);
  first["settings"]["weights"].erase(last_name);
  int v1_steps = 0;
  for (nlohmann::json& a : first["augmentations"]) {
    for (const char* key : {"costs", "weighted_costs"}) a[key].erase(last_name);
    for (nlohmann::json& step : a["trace"]) {
      for (const char* key : {"costs", "weighted_costs", "gradients"}) step[key].erase(last_name);
    }
  }
  const AugmentationRun first_back = augmentationsFromJson(first, v1);
  EXPECT_FALSE(first_back.compact_trace);
  for (const AugmentationResult& b : first_back.augmentations) {
    for (const TraceStep& step : b.trace.steps) {
      EXPECT_EQ(step.objectives[kObjectiveCount - 1].gradient, Vector6d::Zero());
      EXPECT_EQ(step.objectives[kObjectiveCount - 1].cost, 0.0);
      ++v1_steps;
    }
  }
  EXPECT_GE(v1_steps, 20);
  std::filesystem::remove_all(dir);

#ifdef AUGSCOPE_TEST_OBJECTIVE
  // Weight 0: the probe changes no result (its weighted cost is zero at every step). Its cost is
  // what its header says, recomputed here from the recorded ropes moved by each step's transform.
  for (const AugmentationResult& r : run.augmentations) {
    for (const TraceStep& s : r.trace.steps) {
      const Example moved = transformExample(problem.original, s.X, problem.moved.centroid);
      double sum = 0;
      int n = 0;
      for (size_t t = 0; t < moved.states.size(); ++t) {
        for (size_t i = 0; i < moved.states[t].rope.size(); ++i) {
          sum += (moved.states[t].rope[i] - problem.original.states[t].rope[i]).squaredNorm();
          ++n;
        }
      }
      EXPECT_NEAR(s.objectives[kProbeObjective].cost, 0.5 * sum / n, 1e-12);
      EXPECT_EQ(s.objectives[kProbeObjective].weighted, 0.0);
    }
  }
#endif
}

}  // namespace
}  // namespace augment
