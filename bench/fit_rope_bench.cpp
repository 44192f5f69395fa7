// fit-rope per state, one core: filtering and fitting a 2,000-point synthetic depth-camera cloud
// (augment/synthetic_cloud.h: σ = 2 mm, 5% outliers, two gaps of up to 8 cm) of each bundled
// state, with the environment and gripper exclusion of the bundled bay and, from a recording's
// second state on, the previous state as prior (two refinements, as fit-rope runs them). The
// floor is PCL's voxel grid over the same cloud (the first step of the filter, one pass over the
// points); the benchmark reports the median per state, the floor's median and their ratio.
// Run: build/bench/augscope_bench --benchmark_filter=FitRope
#include <benchmark/benchmark.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <vector>

#include "augment/cloud_exclusion.h"
#include "augment/cloud_filter.h"
#include "augment/example.h"
#include "augment/recording_fit.h"
#include "augment/robot.h"
#include "augment/rope_fit.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "augment/seeds.h"
#include "augment/synthetic_cloud.h"
#include "bench/wall_timing.h"

namespace {

namespace fs = std::filesystem;

struct BenchState {
  augment::Points cloud, prior;  // prior: the previous state's true rope (empty for a first state)
  std::array<Eigen::Vector3d, 2> grippers;
  std::function<bool(const Eigen::Vector3d&)> excluded;
};

struct BenchFit {
  augment::Scene scene;
  augment::SignedDistanceField sdf;
  std::unique_ptr<augment::RobotModel> robot;
  std::unique_ptr<augment::CloudExclusion> exclusion;
  std::vector<BenchState> states;
};

const BenchFit& fitBay() {
  static const BenchFit* const instance = [] {
    auto* b = new BenchFit;
    const fs::path root(AUGSCOPE_SOURCE_DIR);
    b->scene = augment::loadScene(root / "scenes" / "engine_bay.json");
    b->sdf = augment::sceneSdf(b->scene, augment::defaultSdfCacheDir());
    b->robot = std::make_unique<augment::RobotModel>(augment::RobotModel::load(b->scene.robot));
    b->exclusion = std::make_unique<augment::CloudExclusion>(&b->sdf, 0.01, b->robot.get());
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(root / "assets" / "examples"))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    const auto names = b->robot->jointNames();
    for (const fs::path& file : files) {
      const augment::Example ex = augment::loadExample(file, b->scene.rope.points);
      for (size_t k = 0; k < ex.states.size(); ++k) {
        BenchState s;
        s.cloud = augment::syntheticRopeCloud(ex.states[k].rope, b->scene.rope.radius, {},
                                              augment::splitmix64(k ^ augment::fnv1a64(ex.name)));
        if (k > 0) s.prior = ex.states[k - 1].rope;
        s.grippers = ex.states[k].grippers;
        std::vector<double> q = b->robot->homeJoints();
        for (size_t i = 0; i < names.size(); ++i)
          for (size_t j = 0; j < ex.joint_names.size(); ++j)
            if (ex.joint_names[j] == names[i]) q[i] = ex.states[k].joints[j];
        s.excluded = b->exclusion->forState(q);
        b->states.push_back(std::move(s));
      }
    }
    return b;
  }();
  return *instance;
}

using bench::medianMs;
using bench::timeMs;

void voxelFloor(const augment::Points& cloud) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr raw(new pcl::PointCloud<pcl::PointXYZ>);
  for (const Eigen::Vector3d& p : cloud)
    raw->push_back(pcl::PointXYZ(p.cast<float>().x(), p.cast<float>().y(), p.cast<float>().z()));
  pcl::PointCloud<pcl::PointXYZ> out;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(raw);
  grid.setLeafSize(0.006f, 0.006f, 0.006f);
  grid.filter(out);
  benchmark::DoNotOptimize(out.size());
}

// One iteration = one state filtered and fitted (cycling through all bundled states).
void BM_FitRopeState(benchmark::State& state) {
  const BenchFit& b = fitBay();
  if (b.states.empty()) {
    state.SkipWithError("no recordings in assets/examples");
    return;
  }
  size_t next = 0;
  std::vector<double> ms, floor;
  for (auto _ : state) {
    const BenchState& s = b.states[next++ % b.states.size()];
    ms.push_back(timeMs([&] {
      const augment::FilteredCloud filtered = augment::filterRopeCloud(s.cloud, {}, s.excluded);
      const augment::RopeFitInput in =
          augment::ropeFitInput(b.scene, filtered.points, s.grippers,
                                s.prior.empty() ? nullptr : &s.prior, b.exclusion->environment());
      benchmark::DoNotOptimize(augment::fitRope(in).rope.data());
    }));
  }
  for (size_t i = 0; i < 3 * b.states.size(); ++i)
    floor.push_back(timeMs([&] { voxelFloor(b.states[i % b.states.size()].cloud); }));
  state.counters["median_ms"] = medianMs(ms);
  state.counters["floor_ms"] = medianMs(floor);
  state.counters["ratio"] = medianMs(ms) / medianMs(floor);
  state.counters["points"] = static_cast<double>(b.states[0].cloud.size());
}
BENCHMARK(BM_FitRopeState)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
