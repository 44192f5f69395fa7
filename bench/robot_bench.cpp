// Timings of RobotModel on the bundled bimanual robot: loading, FK, visuals, and position IK of
// both arms from a near seed (the optimizer's case: targets moved from a solved state) and from
// home (recordings without a seed). Run: build/bench/augscope_bench --benchmark_filter=Robot
#include <benchmark/benchmark.h>

#include <random>

#include "augment/robot.h"

namespace {

augment::RobotSpec benchSpec() {
  augment::RobotSpec spec;
  spec.urdf = std::filesystem::path(AUGSCOPE_SOURCE_DIR) / "assets/robot/bimanual.urdf";
  spec.X_WB.translation() = Eigen::Vector3d(0, -0.15, -0.6);
  spec.grippers[0].link = "left_tool";
  spec.grippers[1].link = "right_tool";
  return spec;
}

const augment::RobotModel& benchRobot() {
  static const augment::RobotModel robot = augment::RobotModel::load(benchSpec());
  return robot;
}

// Targets uniformly in the scene's reach region (left arm x in [-0.45, 0.15], right in
// [-0.15, 0.45], y in [0.2, 1.1], z in [0, 0.6]).
std::array<Eigen::Vector3d, 2> regionTargets(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  return {Eigen::Vector3d(-0.45 + 0.6 * u(rng), 0.2 + 0.9 * u(rng), 0.6 * u(rng)),
          Eigen::Vector3d(-0.15 + 0.6 * u(rng), 0.2 + 0.9 * u(rng), 0.6 * u(rng))};
}

struct NearCase {
  std::array<Eigen::Vector3d, 2> targets;
  std::vector<double> seed;
};

// Solved states whose targets are then moved rigidly by up to `shift` metres and rotated about
// their midpoint by up to `angle` radians (the augmentation's transform bounds).
std::vector<NearCase> nearCases(double shift, double angle) {
  const auto& robot = benchRobot();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<NearCase> cases;
  while (cases.size() < 256) {
    const auto start = regionTargets(rng);
    const auto solved = robot.solveIkFromHome(start, 1e-3);
    if (!solved.success) continue;
    const Eigen::Vector3d t = Eigen::Vector3d(u(rng), u(rng), u(rng)) * shift;
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(angle * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
            .toRotationMatrix();
    const Eigen::Vector3d c = 0.5 * (start[0] + start[1]);
    cases.push_back({{R * (start[0] - c) + c + t, R * (start[1] - c) + c + t}, solved.joints});
  }
  return cases;
}

void BM_RobotLoad(benchmark::State& state) {
  const auto spec = benchSpec();
  for (auto _ : state) benchmark::DoNotOptimize(augment::RobotModel::load(spec));
}
BENCHMARK(BM_RobotLoad)->Unit(benchmark::kMillisecond);

void BM_RobotToolPositions(benchmark::State& state) {
  const auto& robot = benchRobot();
  const std::vector<double> q = robot.homeJoints();
  for (auto _ : state) benchmark::DoNotOptimize(robot.toolPositions(q));
}
BENCHMARK(BM_RobotToolPositions)->Unit(benchmark::kMicrosecond);

void BM_RobotVisuals(benchmark::State& state) {
  const auto& robot = benchRobot();
  const std::vector<double> q = robot.homeJoints();
  for (auto _ : state) benchmark::DoNotOptimize(robot.visuals(q));
}
BENCHMARK(BM_RobotVisuals)->Unit(benchmark::kMicrosecond);

// Args: shift in mm, rotation in mrad.
void BM_RobotIkNearSeed(benchmark::State& state) {
  const auto& robot = benchRobot();
  const auto cases = nearCases(state.range(0) * 1e-3, state.range(1) * 1e-3);
  size_t i = 0;
  int64_t solved = 0, iterations = 0, solves = 0;
  for (auto _ : state) {
    const auto& c = cases[i++ % cases.size()];
    const auto r = robot.solveIk(c.targets, c.seed, 1e-3);
    solved += r.success;
    iterations += r.iterations;
    ++solves;
  }
  state.counters["success"] = double(solved) / double(solves);
  state.counters["iterations"] = double(iterations) / double(solves);
}
BENCHMARK(BM_RobotIkNearSeed)
    ->Args({20, 30})
    ->Args({100, 150})
    ->Args({300, 500})
    ->Unit(benchmark::kMicrosecond);

void BM_RobotIkFromHome(benchmark::State& state) {
  const auto& robot = benchRobot();
  std::mt19937 rng(13);
  std::vector<std::array<Eigen::Vector3d, 2>> targets(256);
  for (auto& t : targets) t = regionTargets(rng);
  size_t i = 0;
  int64_t solved = 0, iterations = 0, solves = 0;
  for (auto _ : state) {
    const auto r = robot.solveIkFromHome(targets[i++ % targets.size()], 1e-3);
    solved += r.success;
    iterations += r.iterations;
    ++solves;
  }
  state.counters["success"] = double(solved) / double(solves);
  state.counters["iterations"] = double(iterations) / double(solves);
}
BENCHMARK(BM_RobotIkFromHome)->Unit(benchmark::kMicrosecond);

// Unreachable left target (2 m beyond the reach): the cost of a failing solve without restarts.
void BM_RobotIkUnreachable(benchmark::State& state) {
  const auto& robot = benchRobot();
  const std::array<Eigen::Vector3d, 2> targets{Eigen::Vector3d(-0.2, 2.8, 0.3),
                                               Eigen::Vector3d(0.2, 0.6, 0.2)};
  const auto seed = robot.homeJoints();
  for (auto _ : state) benchmark::DoNotOptimize(robot.solveIk(targets, seed, 1e-3));
}
BENCHMARK(BM_RobotIkUnreachable)->Unit(benchmark::kMicrosecond);

}  // namespace
