// SDF benchmarks on the bundled engine-bay meshes: building the default grid (1 cm over
// x[-0.6, 0.6] y[0, 1.9] z[-0.1, 0.8]), loading it from the cache, and value+gradient queries.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "augment/sdf.h"

namespace {

namespace fs = std::filesystem;

const std::vector<augment::TriangleMesh>& bayMeshes() {
  static const std::vector<augment::TriangleMesh> meshes = [] {
    std::vector<augment::TriangleMesh> out;
    for (const char* part :
         {"platform", "front", "engine", "tank", "pulley", "alternator", "hood"}) {
      out.push_back(augment::loadMesh(fs::path(AUGSCOPE_SOURCE_DIR) / "assets" / "meshes" /
                                      (std::string(part) + ".obj")));
    }
    return out;
  }();
  return meshes;
}

std::vector<const augment::TriangleMesh*> bayPointers() {
  std::vector<const augment::TriangleMesh*> out;
  for (const augment::TriangleMesh& m : bayMeshes()) out.push_back(&m);
  return out;
}

void BM_SdfBuildDefaultGrid(benchmark::State& state) {
  const auto meshes = bayPointers();
  for (auto _ : state) {
    augment::SignedDistanceField sdf = augment::buildSdf(meshes, augment::SdfSettings{});
    benchmark::DoNotOptimize(sdf.values.data());
  }
  state.counters["voxels"] = 120.0 * 190 * 90;
}
BENCHMARK(BM_SdfBuildDefaultGrid)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SdfCacheLoad(benchmark::State& state) {
  const auto meshes = bayPointers();
  const fs::path dir =
      fs::temp_directory_path() / ("augscope_sdf_bench_" + std::to_string(::getpid()));
  augment::SdfBuildStats stats;
  augment::cachedSdf(meshes, augment::SdfSettings{}, dir, &stats);  // build and write once
  for (auto _ : state) {
    augment::SignedDistanceField sdf =
        augment::cachedSdf(meshes, augment::SdfSettings{}, dir, &stats);
    if (!stats.from_cache) state.SkipWithError("not loaded from the cache");
    benchmark::DoNotOptimize(sdf.values.data());
  }
  state.counters["MB"] = 120.0 * 190 * 90 * 4 / 1e6;
  fs::remove_all(dir);
}
BENCHMARK(BM_SdfCacheLoad)->Unit(benchmark::kMillisecond);

void BM_SdfValueAndGradient(benchmark::State& state) {
  static const augment::SignedDistanceField sdf =
      augment::buildSdf(bayPointers(), augment::SdfSettings{});
  // Points over the robot's reach, where the optimizer queries.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> x(-0.45, 0.45), y(0.2, 1.1), z(0.0, 0.6);
  std::vector<Eigen::Vector3d> points(4096);
  for (Eigen::Vector3d& p : points) p = Eigen::Vector3d(x(rng), y(rng), z(rng));
  size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    Eigen::Vector3d g;
    sum += sdf.value(points[i++ & 4095], &g);
    sum += g.x();
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SdfValueAndGradient);

}  // namespace
