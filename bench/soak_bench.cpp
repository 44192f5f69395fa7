// Soak: 10,000 augmentations of the bundled recordings in one process (the full method: part 1,
// IK, the check; every 10th with its trace, and every 100th run serialized to augmentations.json
// text as `augment` would write it), to show memory stays flat over a long run. Reports the
// resident set (VmRSS) after a warm-up of 500 augmentations and at the end, and the peak (VmHWM)
// over the rest of the run (the kernel's peak is reset after the warm-up through
// /proc/self/clear_refs); prints VmRSS every 1,000 augmentations to stderr.
// Run: build/bench/augscope_bench --benchmark_filter=Soak  (about 2 min on one core)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "augment/robot.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "augment/solver.h"

namespace {

namespace fs = std::filesystem;

// A field of /proc/self/status in MiB ("VmRSS", "VmHWM"); -1 when unavailable.
double statusMiB(const std::string& field) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(field + ":", 0) == 0) return std::stod(line.substr(field.size() + 1)) / 1024.0;
  }
  return -1;
}

struct SoakInput {
  augment::Scene scene;
  augment::SignedDistanceField sdf;
  std::optional<augment::RobotModel> robot;
  std::vector<fs::path> files;
  std::vector<std::unique_ptr<augment::AugmentationProblem>> problems;
};

void BM_SoakAugment(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  SoakInput in;
  const fs::path root = AUGSCOPE_SOURCE_DIR;
  in.scene = augment::loadScene(root / "scenes/engine_bay.json");
  in.sdf = augment::sceneSdf(in.scene, augment::defaultSdfCacheDir());
  in.robot.emplace(augment::RobotModel::load(in.scene.robot));
  for (const auto& e : fs::directory_iterator(root / "assets/examples")) {
    if (e.path().extension() == ".json") in.files.push_back(e.path());
  }
  std::sort(in.files.begin(), in.files.end());
  for (const fs::path& f : in.files) {
    in.problems.push_back(std::make_unique<augment::AugmentationProblem>(
        in.scene, in.sdf, &*in.robot, augment::loadExample(f, in.scene.rope.points)));
  }
  if (in.problems.empty()) {
    state.SkipWithError("no recordings in assets/examples");
    return;
  }
  constexpr int kWarmup = 500;
  double rss_start = 0, rss_end = 0, peak = 0;
  int accepted = 0;
  size_t json_bytes = 0;
  for (auto _ : state) {
    for (int i = 0; i < count; ++i) {
      const size_t p = static_cast<size_t>(i) % in.problems.size();
      augment::AugmentSettings settings;
      settings.seed = 11;
      settings.trace = i % 10 == 0;
      augment::AugmentationResult r = augment::augmentOne(*in.problems[p], settings, i);
      accepted += r.accepted();
      if (i % 100 == 0) {
        augment::AugmentationRun run;
        run.source = in.files[p];
        run.scene = in.scene.file;
        run.example_name = in.problems[p]->original.name;
        run.settings = augment::runSettings(in.scene, settings);
        run.layout = in.problems[p]->moved.layout;
        run.centroid = in.problems[p]->moved.centroid;
        run.augmentations.push_back(std::move(r));
        json_bytes += augment::augmentationsToJson(run, "soak").dump().size();
      }
      if (i + 1 == kWarmup) {
        rss_start = statusMiB("VmRSS");
        std::ofstream("/proc/self/clear_refs") << "5";  // reset VmHWM to the current RSS
      }
      if ((i + 1) % 1000 == 0) {
        std::fprintf(stderr, "soak: %6d augmentations, VmRSS %.1f MiB, VmHWM %.1f MiB\n", i + 1,
                     statusMiB("VmRSS"), statusMiB("VmHWM"));
      }
    }
    rss_end = statusMiB("VmRSS");
    peak = statusMiB("VmHWM");
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * count);
  state.counters["augmentations"] = count;
  state.counters["accepted_fraction"] = static_cast<double>(accepted) / count;
  state.counters["rss_after_warmup_MiB"] = rss_start;
  state.counters["rss_end_MiB"] = rss_end;
  state.counters["peak_rss_after_warmup_MiB"] = peak;
  state.counters["json_MiB"] = static_cast<double>(json_bytes) / (1 << 20);
}
BENCHMARK(BM_SoakAugment)->Arg(10000)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
