// The learned validity model's cost inside the solver: one prediction with its gradient (what
// ValidObjective::evaluate does ~150 times per augmentation), on the bundled model.
// Run: build/bench/augscope_bench --benchmark_filter=ValidModel
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "augment/objectives/valid.h"
#include "augment/seeds.h"
#include "augment/valid_model.h"

namespace {

const augment::ValidModel& model() {
  static const augment::ValidModel* const instance =
      new augment::ValidModel(augment::loadValidModel(std::filesystem::path(AUGSCOPE_SOURCE_DIR) /
                                                      "scenes" / "engine_bay_valid_model.json"));
  return *instance;
}

std::vector<augment::Vector6d> inputs() {
  augment::Rng rng(1);
  std::vector<augment::Vector6d> x(64);
  for (augment::Vector6d& v : x) {
    for (int a = 0; a < 3; ++a) v[a] = rng.uniform(-0.25, 0.25);
    for (int a = 3; a < 6; ++a) v[a] = rng.uniform(-0.5, 0.5);
  }
  return x;
}

void BM_ValidModelPredictWithGradient(benchmark::State& state) {
  const augment::ValidModel& m = model();
  const std::vector<augment::Vector6d> x = inputs();
  size_t i = 0;
  augment::Vector6d g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.predict(x[i++ % x.size()], &g));
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["centers"] = static_cast<double>(m.centers().size());
}
BENCHMARK(BM_ValidModelPredictWithGradient)->Unit(benchmark::kMicrosecond);

// The whole learned objective: tangent (Log), prediction, gradient through J_l⁻ᵀ.
void BM_ValidObjectiveLearned(benchmark::State& state) {
  const augment::ValidObjective objective(std::make_shared<const augment::ValidModel>(model()),
                                          -1e9);
  const std::vector<augment::Vector6d> x = inputs();
  std::vector<augment::TransformedPoints> q(x.size());
  for (size_t k = 0; k < x.size(); ++k) q[k].X = augment::RigidTransform::fromTangent(x[k]);
  size_t i = 0;
  double cost = 0;
  augment::Vector6d g;
  for (auto _ : state) {
    objective.evaluate(q[i++ % q.size()], &cost, &g, nullptr);
    benchmark::DoNotOptimize(cost);
    benchmark::DoNotOptimize(g.data());
  }
}
BENCHMARK(BM_ValidObjectiveLearned)->Unit(benchmark::kMicrosecond);

}  // namespace
