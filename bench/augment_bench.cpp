// Augmentations per second on one core: the full method (part 1, IK for every state, the check) on
// each bundled recording, with and without the trace; the synthetic task without a robot; the
// Gaussian baseline; the hot path, one SDF query with gradient; and replaying a trace on reading.
// Run: build/bench/augscope_bench --benchmark_filter=Augment
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "augment/contact_solver.h"
#include "augment/environment_geometry.h"
#include "augment/evaluation.h"
#include "augment/example.h"
#include "augment/gaussian.h"
#include "augment/robot.h"
#include "augment/robot_collision.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "augment/sdf_batch.h"
#include "augment/seeds.h"
#include "augment/solver.h"
#include "augment/trace_replay.h"

namespace {

namespace fs = std::filesystem;

struct Bundled {
  augment::Scene scene;
  augment::SignedDistanceField sdf;
  std::optional<augment::RobotModel> robot;
  std::vector<std::unique_ptr<augment::AugmentationProblem>> problems;  // the SDF-grid check
  std::unique_ptr<augment::EnvironmentGeometry> geometry;
  std::unique_ptr<augment::RobotCollision> collision;
  // The same examples with the exact checks, without and with re-simulation.
  std::vector<std::unique_ptr<augment::AugmentationProblem>> exact, resim;
};

// The bundled scene and recordings, loaded once (SDF from the default cache).
Bundled* bundled() {
  static std::unique_ptr<Bundled> b = [] {
    auto out = std::make_unique<Bundled>();
    const fs::path root = AUGSCOPE_SOURCE_DIR;
    out->scene = augment::loadScene(root / "scenes/engine_bay.json");
    out->sdf = augment::sceneSdf(out->scene, augment::defaultSdfCacheDir());
    out->robot.emplace(augment::RobotModel::load(out->scene.robot));
    std::vector<fs::path> files;
    if (fs::is_directory(root / "assets/examples")) {
      for (const auto& e : fs::directory_iterator(root / "assets/examples")) {
        if (e.path().extension() == ".json") files.push_back(e.path());
      }
    }
    std::sort(files.begin(), files.end());
    out->geometry = std::make_unique<augment::EnvironmentGeometry>(out->scene);
    out->collision =
        std::make_unique<augment::RobotCollision>(*out->robot, *out->geometry, &out->sdf);
    for (const fs::path& f : files) {
      const augment::Example example = augment::loadExample(f, out->scene.rope.points);
      out->problems.push_back(std::make_unique<augment::AugmentationProblem>(
          out->scene, out->sdf, &*out->robot, example));
      for (auto* list : {&out->exact, &out->resim}) {
        list->push_back(std::make_unique<augment::AugmentationProblem>(out->scene, out->sdf,
                                                                       &*out->robot, example));
        list->back()->enableExactChecks(*out->geometry, out->collision.get());
      }
      out->resim.back()->enableResimulation();
    }
    return out;
  }();
  return b.get();
}

// One augmentation per iteration, the problems in turn; counts the accepted share.
void augmentInTurn(benchmark::State& state,
                   const std::vector<std::unique_ptr<augment::AugmentationProblem>>& problems,
                   bool trace, augment::SolverKind solver) {
  std::uint64_t i = 0;
  int accepted = 0;
  for (auto _ : state) {
    const augment::AugmentationProblem& p = *problems[i % problems.size()];
    const augment::AugmentationResult r =
        augment::optimizeAugmentation(p, augment::splitmix64(i), trace, solver);
    accepted += r.accepted();
    benchmark::DoNotOptimize(r.final.t);
    ++i;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["accepted_fraction"] =
      benchmark::Counter(static_cast<double>(accepted) / static_cast<double>(state.iterations()));
}

// All bundled recordings in turn, one augmentation per iteration.
void BM_AugmentBundled(benchmark::State& state) {
  Bundled* b = bundled();
  if (b->problems.empty()) {
    state.SkipWithError("no recordings in assets/examples");
    return;
  }
  augmentInTurn(state, b->problems, state.range(0) != 0, augment::SolverKind::kPaper);
}
BENCHMARK(BM_AugmentBundled)->ArgName("trace")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Replaying a compact trace on reading (trace_replay.h): every step of one traced augmentation
// per bundled recording (the contact solver, checked), re-evaluated; items are steps.
void BM_ReplayTrace(benchmark::State& state) {
  Bundled* b = bundled();
  if (b->exact.empty()) {
    state.SkipWithError("no recordings in assets/examples");
    return;
  }
  std::vector<augment::AugmentationResult> results;
  std::vector<std::unique_ptr<augment::TraceReplay>> replays;
  const augment::Scene settings = augment::sceneWithRunSettings(
      b->scene, augment::runSettings(b->scene, augment::AugmentSettings()));
  for (size_t p = 0; p < b->exact.size(); ++p) {
    results.push_back(augment::optimizeAugmentation(*b->exact[p], augment::splitmix64(p), true,
                                                    augment::SolverKind::kContact));
    replays.push_back(
        std::make_unique<augment::TraceReplay>(settings, b->sdf, b->exact[p]->moved, &*b->robot));
  }
  int64_t steps = 0;
  for (auto _ : state) {
    for (size_t p = 0; p < results.size(); ++p) {
      augment::replayTrace(*replays[p], results[p], "bench");
      steps += static_cast<int64_t>(results[p].trace.steps.size());
    }
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_ReplayTrace)->Unit(benchmark::kMillisecond);

// What accepted means now: the exact checks and collision-free IK, with either part-1 solver
// (0 paper, 1 contact), without or with re-simulation; all bundled recordings in turn.
void BM_AugmentBundledChecked(benchmark::State& state) {
  Bundled* b = bundled();
  if (b->exact.empty()) {
    state.SkipWithError("no recordings in assets/examples");
    return;
  }
  const augment::SolverKind solver =
      state.range(0) != 0 ? augment::SolverKind::kContact : augment::SolverKind::kPaper;
  augmentInTurn(state, state.range(1) != 0 ? b->resim : b->exact, false, solver);
}
BENCHMARK(BM_AugmentBundledChecked)
    ->ArgNames({"contact", "resim"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMicrosecond);

// The parts of one checked augmentation, each timed alone on the same candidates: the contact
// solver's result for the bundled recordings in turn (kCandidatesPerRecording seeds each, drawn
// once). Items are augmentations, so each part's time per item adds up to about the whole:
//   transform     part 1 (the contact solver), from the drawn target
//   ik_plain      plain IK of every state (the floor's robot part)
//   ik_checked    collision-free IK of every state: plain IK, the robot check, and clearance IK
//                 from up to robot.ik_attempts starts where a link is too close
//   robot_check   one robot check (RobotCollision::collisions) per state at the plain IK joints
//   exact_check   the exact tube and occupancy check (exactCheck)
//   resim         re-simulation of the candidate (resimulationError)
constexpr int kCandidatesPerRecording = 8;

struct Candidate {
  const augment::AugmentationProblem* plain = nullptr;  // SDF-grid problem: plain IK
  const augment::AugmentationProblem* exact = nullptr;  // exact checks, collision-free IK
  augment::RigidTransform target;                       // the drawn target
  augment::RigidTransform X;                            // part 1's result for it
  augment::Example augmented;                           // rope transformed, joints not solved yet
  std::vector<std::vector<double>> ik;                  // plain IK joints per state (robot order)
};

const std::vector<Candidate>& candidates() {
  static const std::vector<Candidate> list = [] {
    Bundled* b = bundled();
    std::vector<Candidate> out;
    std::uint64_t i = 0;
    for (int k = 0; k < kCandidatesPerRecording; ++k) {
      for (size_t e = 0; e < b->exact.size(); ++e, ++i) {
        Candidate c;
        c.plain = b->problems[e].get();
        c.exact = b->exact[e].get();
        c.target = augment::drawTarget(b->scene.transform_bounds, augment::splitmix64(i));
        c.X = augment::solveTransformKeepingContacts(*c.exact, c.target, nullptr);
        c.augmented = augment::transformExample(c.exact->original, c.X, c.exact->moved.centroid);
        augment::Example solved = c.augmented;
        augment::solveRobot(*c.plain, solved);
        for (const augment::State& s : solved.states) {
          std::vector<double> q;
          for (int j : c.plain->joint_from_example) q.push_back(s.joints.at(j));
          c.ik.push_back(q);
        }
        out.push_back(std::move(c));
      }
    }
    return out;
  }();
  return list;
}

void BM_AugmentPart(benchmark::State& state) {
  Bundled* b = bundled();
  if (b->exact.empty()) {
    state.SkipWithError("no recordings in assets/examples");
    return;
  }
  const std::vector<Candidate>& list = candidates();
  size_t i = 0;
  for (auto _ : state) {
    const Candidate& c = list[i++ % list.size()];
    switch (state.range(0)) {
      case 0:
        benchmark::DoNotOptimize(
            augment::solveTransformKeepingContacts(*c.exact, c.target, nullptr).t);
        break;
      case 1:
      case 2: {
        augment::Example augmented = c.augmented;
        const augment::RobotSolution r =
            augment::solveRobot(state.range(0) == 1 ? *c.plain : *c.exact, augmented);
        benchmark::DoNotOptimize(r.errors.data());
        break;
      }
      case 3:
        for (const std::vector<double>& q : c.ik) {
          benchmark::DoNotOptimize(b->collision->collisions(q, b->scene.robot.collision_margin));
        }
        break;
      case 4: {
        const augment::TransformedPoints q(c.exact->moved, c.X);
        benchmark::DoNotOptimize(augment::exactCheck(*b->geometry, b->sdf, c.exact->exact,
                                                     c.augmented, q,
                                                     augment::exactSettings(b->scene)));
        break;
      }
      case 5:
        benchmark::DoNotOptimize(augment::resimulationError(
            b->sdf, augment::ropeSimSettings(b->scene), c.exact->held, c.augmented));
        break;
    }
  }
  static const char* const kNames[] = {"transform",   "ik_plain",    "ik_checked",
                                       "robot_check", "exact_check", "resim"};
  state.SetLabel(kNames[state.range(0)]);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_AugmentPart)->ArgName("part")->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);

// Per recording, without trace.
void BM_AugmentRecording(benchmark::State& state) {
  Bundled* b = bundled();
  if (state.range(0) >= static_cast<int64_t>(b->problems.size())) {
    state.SkipWithError("no such recording");
    return;
  }
  const augment::AugmentationProblem& p = *b->problems[state.range(0)];
  state.SetLabel(p.original.name);
  std::uint64_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(augment::optimizeAugmentation(p, augment::splitmix64(i++), false));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_AugmentRecording)->DenseRange(0, 8)->Unit(benchmark::kMicrosecond);

void BM_AugmentGaussian(benchmark::State& state) {
  Bundled* b = bundled();
  if (b->problems.empty()) {
    state.SkipWithError("no recordings in assets/examples");
    return;
  }
  std::uint64_t i = 0;
  for (auto _ : state) {
    const augment::AugmentationProblem& p = *b->problems[i % b->problems.size()];
    benchmark::DoNotOptimize(augment::gaussianAugmentation(p, augment::splitmix64(i), false));
    ++i;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_AugmentGaussian)->Unit(benchmark::kMicrosecond);

// 4096 points spread uniformly over the bay, the same for every run.
std::vector<Eigen::Vector3d> pointsOverTheBay() {
  augment::Rng rng(1);
  std::vector<Eigen::Vector3d> points(4096);
  for (auto& p : points) {
    p = Eigen::Vector3d(rng.uniform(-0.5, 0.5), rng.uniform(0.2, 1.2), rng.uniform(0.0, 0.6));
  }
  return points;
}

// One SDF query with gradient at points spread over the bay (the solver's hot path).
void BM_AugmentSdfQuery(benchmark::State& state) {
  Bundled* b = bundled();
  const std::vector<Eigen::Vector3d> points = pointsOverTheBay();
  size_t i = 0;
  Eigen::Vector3d g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(b->sdf.value(points[i++ & 4095], &g));
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_AugmentSdfQuery);

// The same points through sampleSdf, 256 per call (about one evaluation's pending rope points):
// arg 0 the scalar path, 1 the AVX2 path. Items are points.
void BM_AugmentSdfBatch(benchmark::State& state) {
  Bundled* b = bundled();
  const std::vector<Eigen::Vector3d> points = pointsOverTheBay();
  std::vector<int> index(points.size());
  std::iota(index.begin(), index.end(), 0);
  const augment::SdfSampler sampler(b->sdf);
  augment::SdfSamples samples;
  const size_t batch = 256;
  size_t i = 0;
  for (auto _ : state) {
    const int* at = index.data() + (i++ * batch) % points.size();
    if (state.range(0) == 0) {
      augment::sampleSdfScalar(sampler, points.data(), at, batch, &samples);
    } else if (!augment::sampleSdfAvx2(sampler, points.data(), at, batch, &samples)) {
      state.SkipWithError("this CPU has no AVX2");
      return;
    }
    benchmark::DoNotOptimize(samples.value.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * batch));
}
BENCHMARK(BM_AugmentSdfBatch)->ArgName("avx2")->Arg(0)->Arg(1);

}  // namespace
