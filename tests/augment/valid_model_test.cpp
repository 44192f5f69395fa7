// The learned validity model (valid_model.h, valid_labels.h): the bundled model ranks fresh
// simulated transforms as simulation does, turning the rope sideways costs far more than identity,
// files round-trip exactly and bad files fail with one line naming the file, and the learned
// ValidObjective's gradient matches central differences.
#include "augment/valid_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "augment/objectives.h"
#include "augment/scene.h"
#include "augment/seeds.h"
#include "augment/valid_labels.h"
#include "common/gradient_checker.h"
#include "common/run_command.h"
#include "common/synthetic_scene.h"
#include "core/input_error.h"

namespace augment {
namespace {

namespace fs = std::filesystem;
using testing_common::sourceDir;

fs::path bundledModel() {
  return sourceDir() / "scenes" / "engine_bay_valid_model.json";
}

RigidTransform rotation(const Eigen::Vector3d& omega, const Eigen::Vector3d& t = {0, 0, 0}) {
  Vector6d xi;
  xi << t, omega;
  return RigidTransform::fromTangent(xi);
}

// Free-space labels of fresh transforms (another seed than the bundled model's training draws).
class ValidLabelsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(loadScene(sourceDir() / "scenes" / "engine_bay.json"));
    free_ = new SignedDistanceField(freeSpaceSdf());
    std::vector<Example> examples;
    // hanging_free#0 and snagged_pulley#0: neither is among the bundled model's 6 training states.
    for (const char* name : {"hanging_free", "snagged_pulley"})
      examples.push_back(loadExample(testing_common::examplePath(name), scene_->rope.points));
    states_ = new std::vector<ValidTestState>(
        validTestStates(*free_, ropeSimSettings(*scene_), heldIndices(*scene_), examples, 2));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete free_;
    delete states_;
  }
  static double label(const RigidTransform& X) {
    double sum = 0;
    for (const ValidTestState& s : *states_)
      sum += validLabel(*free_, ropeSimSettings(*scene_), heldIndices(*scene_), s, X);
    return sum / states_->size();
  }
  static Scene* scene_;
  static SignedDistanceField* free_;
  static std::vector<ValidTestState>* states_;
};
Scene* ValidLabelsTest::scene_ = nullptr;
SignedDistanceField* ValidLabelsTest::free_ = nullptr;
std::vector<ValidTestState>* ValidLabelsTest::states_ = nullptr;

TEST_F(ValidLabelsTest, TranslationAndTurningAboutTheVerticalCostNothingInFreeSpace) {
  EXPECT_LT(label(RigidTransform::identity()), 1e-3);
  EXPECT_LT(label(rotation({0, 0, 0}, {0.2, -0.1, 0.15})), 1e-3);
  EXPECT_LT(label(rotation({0, 0, 1.2})), 5e-3);
  EXPECT_GT(label(rotation({M_PI / 2, 0, 0})), 0.05);
}

TEST_F(ValidLabelsTest, BundledModelRanksFreshTransformsAsSimulationDoes) {
  const ValidModel model = loadValidModel(bundledModel());
  const std::vector<RigidTransform> draws = sampleValidTransforms(12345, 40);
  std::vector<double> predicted, simulated;
  for (const RigidTransform& X : draws) {
    predicted.push_back(model.predict(X));
    simulated.push_back(label(X));
  }
  // Measured 0.971 with these 40 draws on these 2 unseen test states (the model reports 0.999 on
  // its own held-out split of transforms); 0.9 leaves room for other builds' rounding, which
  // changes simulated labels slightly.
  const double rho = spearman(predicted, simulated);
  RecordProperty("spearman", std::to_string(rho));
  EXPECT_GT(rho, 0.9);
}

TEST(ValidModel, TurningTheRopeSidewaysScoresFarAboveIdentity) {
  const ValidModel model = loadValidModel(bundledModel());
  const double identity = model.predict(RigidTransform::identity());
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)}) {
    const double sideways = model.predict(rotation(M_PI / 2 * axis));
    EXPECT_GT(sideways, identity + 0.05) << axis.transpose();
  }
  // Turning about the vertical is free in free space, and the model has learned it.
  EXPECT_LT(model.predict(rotation({0, 0, 1.5})), identity + 0.02);
  EXPECT_LT(std::abs(identity), 0.02);
}

TEST(ValidModel, SaveLoadRoundTripPredictsIdentically) {
  const ValidModel model = loadValidModel(bundledModel());
  const fs::path file = testing_common::freshDir("valid_model") / "model.json";
  saveValidModel(model, file);
  const ValidModel again = loadValidModel(file);
  EXPECT_EQ(again.training, model.training);
  Rng rng(3);
  for (int i = 0; i < 50; ++i) {
    Vector6d x;
    for (int a = 0; a < 6; ++a) x[a] = rng.uniform(-1, 1);
    Vector6d g1, g2;
    EXPECT_EQ(model.predict(x, &g1), again.predict(x, &g2));
    EXPECT_EQ(g1, g2);
  }
}

TEST(ValidModel, FitRecoversASmoothFunction) {
  Rng rng(7);
  std::vector<Vector6d> x;
  std::vector<double> y;
  for (int i = 0; i < 400; ++i) {
    Vector6d v;
    for (int a = 0; a < 6; ++a) v[a] = rng.uniform(-1, 1);
    x.push_back(v);
    y.push_back(v[3] * v[3] + 0.5 * std::sin(2 * v[4]));
  }
  const ValidFit fit = learnValidModel(x, y, 150, nlohmann::json::object());
  // Label std ≈ 0.4; a smooth 2-D function in 6-D with 340 samples fits to a few hundredths.
  EXPECT_LT(fit.test_rmse, 0.05);
  EXPECT_GT(fit.test_spearman, 0.97);
  EXPECT_EQ(fit.train + fit.validation + fit.test, 400);
}

TEST(ValidObjectiveLearned, GradientMatchesCentralDifferences) {
  const ValidModel model = loadValidModel(bundledModel());
  auto shared = std::make_shared<const ValidModel>(model);
  const Example example = testing_common::syntheticExample();
  const MovedPoints moved = collectMovedPoints(example, 1);
  // Threshold below every value so the max is f itself.
  const ValidObjective objective(shared, -1e9);
  Rng rng(11);
  for (int i = 0; i < 20; ++i) {
    Vector6d xi;
    for (int a = 0; a < 3; ++a) xi[a] = rng.uniform(-0.25, 0.25);
    for (int a = 3; a < 6; ++a) xi[a] = rng.uniform(-1.5, 1.5);  // |ω| < 2.6 < π: no wrap
    const testing_common::GradientCheck check =
        testing_common::checkGradient(objective, moved, RigidTransform::fromTangent(xi));
    // h = 1e-6 on a smooth function of size ~0.1: central differences agree to ~1e-7 relative;
    // the 1e-3 floor (in metres per unit) keeps near-zero components from dividing roundoff.
    EXPECT_LT(check.worst_relative_error, 1e-5) << check.describe();
  }
  // At or below the threshold the cost is the threshold and the gradient is zero.
  const ValidObjective floor(shared, 10.0);
  double cost = 0;
  Vector6d g = Vector6d::Ones();
  floor.evaluate(TransformedPoints(moved, RigidTransform::identity()), &cost, &g, nullptr);
  EXPECT_EQ(cost, 10.0);
  EXPECT_EQ(g, Vector6d::Zero());
}

TEST(ValidObjectiveLearned, SceneWithAModelUsesItAndTheRuleStaysTheDefault) {
  Scene scene = testing_common::syntheticScene();
  const SignedDistanceField sdf = testing_common::syntheticSdf();
  const MovedPoints moved = collectMovedPoints(testing_common::syntheticExample(), 1);
  EXPECT_FALSE(makeObjectives(scene, sdf, moved).valid.model);
  setValidModel(scene, bundledModel());
  scene.valid.threshold = 0.01;
  const ObjectiveSet set = makeObjectives(scene, sdf, moved);
  ASSERT_TRUE(set.valid.model);
  double cost = 0;
  set.valid.evaluate(TransformedPoints(moved, rotation({M_PI / 2, 0, 0})), &cost, nullptr, nullptr);
  EXPECT_EQ(cost, std::max(0.01, set.valid.model->predict(rotation({M_PI / 2, 0, 0}))));
}

// ---- Bad model files: one-line core::InputError naming the model file. ----

std::string loadError(const std::string& name, const std::string& contents) {
  const fs::path dir = testing_common::freshDir("bad_valid_model");
  const fs::path file = dir / name;
  if (!contents.empty()) std::ofstream(file) << contents;
  try {
    loadValidModel(file);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

nlohmann::json bundledJson() {
  return nlohmann::json::parse(testing_common::slurp(bundledModel()));
}

TEST(ValidModelFile, BadFilesGiveOneLineErrorsNamingTheFile) {
  std::string e = loadError("missing.json", "");
  EXPECT_NE(e.find("missing.json: validity model file not found"), std::string::npos) << e;
  e = loadError("broken.json", "{\"format\": ");
  EXPECT_NE(e.find("broken.json"), std::string::npos) << e;

  nlohmann::json j = bundledJson();
  j["input_size"] = 7;
  e = loadError("size.json", j.dump());
  EXPECT_NE(e.find("size.json: input_size is 7, expected 6"), std::string::npos) << e;

  j = bundledJson();
  j["weights"][3] = nullptr;  // what a NaN weight becomes in JSON
  e = loadError("nan.json", j.dump());
  EXPECT_NE(e.find("nan.json: weights"), std::string::npos) << e;

  j = bundledJson();
  j["weights"].erase(0);
  e = loadError("count.json", j.dump());
  EXPECT_NE(e.find("count.json: weights has"), std::string::npos) << e;

  j = bundledJson();
  j["format"] = "something-else";
  e = loadError("format.json", j.dump());
  EXPECT_NE(e.find("format.json: format"), std::string::npos) << e;

  j = bundledJson();
  j["centers"][0] = {1, 2, 3};
  e = loadError("center.json", j.dump());
  EXPECT_NE(e.find("center.json: centers[0] has 3 values, expected 6"), std::string::npos) << e;

  EXPECT_EQ(e.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace augment
