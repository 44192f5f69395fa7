// Rope simulator timings, one core: re-simulating every action of the bundled recordings in the
// engine-bay SDF (what `augscope evaluate` does per augmentation) and one bare time step with
// the rope in contact. Run: build/bench/augscope_bench --benchmark_filter=RopeSim
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "augment/example.h"
#include "augment/rope_sim.h"
#include "augment/scene.h"
#include "augment/sdf.h"

namespace {

namespace fs = std::filesystem;

struct RecordedAction {
  augment::Points rope;
  std::array<Eigen::Vector3d, 2> grippers;
  augment::Action action;
};

struct BenchBay {
  augment::Scene scene;
  augment::SignedDistanceField sdf;
  std::vector<RecordedAction> actions;
};

const BenchBay& bay() {
  static const BenchBay* const instance = [] {
    auto* b = new BenchBay;
    const fs::path root(AUGSCOPE_SOURCE_DIR);
    b->scene = augment::loadScene(root / "scenes" / "engine_bay.json");
    b->sdf = augment::sceneSdf(b->scene, augment::defaultSdfCacheDir());
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(root / "assets" / "examples")) {
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      const augment::Example example = augment::loadExample(file, b->scene.rope.points);
      for (size_t a = 0; a < example.actions.size(); ++a) {
        b->actions.push_back(
            {example.states[a].rope, example.states[a].grippers, example.actions[a]});
      }
    }
    return b;
  }();
  return *instance;
}

// One iteration = one recorded action re-simulated (cycling through all of them).
void BM_RopeSimRecordedAction(benchmark::State& state) {
  const BenchBay& b = bay();
  if (b.actions.empty()) {
    state.SkipWithError("no recordings in assets/examples");
    return;
  }
  const augment::RopeSimSettings settings = augment::ropeSimSettings(b.scene);
  const std::array<int, 2> held = augment::heldIndices(b.scene);
  size_t next = 0;
  int64_t steps = 0;
  for (auto _ : state) {
    const RecordedAction& a = b.actions[next];
    next = (next + 1) % b.actions.size();
    augment::RopeSimSummary summary;
    augment::Points rope =
        augment::simulateAction(b.sdf, settings, a.rope, a.grippers, a.action, held, &summary);
    benchmark::DoNotOptimize(rope.data());
    steps += summary.steps;
  }
  state.counters["actions"] = static_cast<double>(b.actions.size());
  state.counters["steps_per_action"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_RopeSimRecordedAction)->Unit(benchmark::kMillisecond);

// One time step of a rope lying over the engine (most points in contact).
void BM_RopeSimStep(benchmark::State& state) {
  const BenchBay& b = bay();
  if (b.actions.empty()) {
    state.SkipWithError("no recordings in assets/examples");
    return;
  }
  const augment::RopeSimSettings settings = augment::ropeSimSettings(b.scene);
  augment::RopeSimulator sim(b.sdf, settings, augment::heldIndices(b.scene));
  sim.reset(b.actions.front().rope);
  const std::array<Eigen::Vector3d, 2> grippers = sim.grippers();
  for (auto _ : state) {
    sim.step(grippers);
    benchmark::DoNotOptimize(sim.points().data());
  }
}
BENCHMARK(BM_RopeSimStep)->Unit(benchmark::kMicrosecond);

}  // namespace
