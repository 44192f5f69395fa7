// Soak: 75,000 augmentations of the bundled recordings in one process (the full method: part 1,
// IK, the check), every one with its trace, written as `batch` writes them: each 25 an example's
// folder (augmentations.json, trace.bin, trace.csv, aug_NNN.json), into one folder that each
// write replaces. Shows that memory stays flat over a dataset-sized run: reports the mean resident
// set (VmRSS, sampled every 250 augmentations) over the first and the last tenth of the run and
// their ratio, and the peak (VmHWM) after a warm-up of 500 (reset then through
// /proc/self/clear_refs); prints VmRSS every 5,000 augmentations to stderr.
// Run: build/bench/augscope_bench --benchmark_filter=Soak  (a few minutes on one core)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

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
  constexpr int kWarmup = 500, kPerRun = 25, kSample = 250;
  const fs::path out = fs::temp_directory_path() / ("augscope_soak_" + std::to_string(getpid()));
  double first_tenth = 0, last_tenth = 0, peak = 0;
  int first_samples = 0, last_samples = 0, accepted = 0;
  size_t written_bytes = 0;
  for (auto _ : state) {
    augment::AugmentationRun run;
    for (int i = 0; i < count; ++i) {
      const size_t p = static_cast<size_t>(i / kPerRun) % in.problems.size();
      augment::AugmentSettings settings;
      settings.seed = 11;
      settings.trace = true;
      settings.trace_contributions = false;  // as batch: trace.bin keeps none
      run.augmentations.push_back(augment::augmentOne(*in.problems[p], settings, i % kPerRun));
      accepted += run.augmentations.back().accepted();
      if ((i + 1) % kPerRun == 0) {
        run.source = in.files[p];
        run.scene = in.scene.file;
        run.example_name = in.problems[p]->original.name;
        run.settings = augment::runSettings(in.scene, settings);
        run.layout = in.problems[p]->moved.layout;
        run.centroid = in.problems[p]->moved.centroid;
        augment::writeAugmentationOutputs(run, out);
        for (const auto& e : fs::directory_iterator(out)) written_bytes += fs::file_size(e.path());
        run = augment::AugmentationRun();
      }
      if (i + 1 == kWarmup) std::ofstream("/proc/self/clear_refs") << "5";  // VmHWM := VmRSS
      if ((i + 1) % kSample == 0) {
        const double rss = statusMiB("VmRSS");
        if (i < count / 10) first_tenth += rss, ++first_samples;
        if (i >= count - count / 10) last_tenth += rss, ++last_samples;
      }
      if ((i + 1) % 5000 == 0) {
        std::fprintf(stderr, "soak: %6d augmentations, VmRSS %.1f MiB, VmHWM %.1f MiB\n", i + 1,
                     statusMiB("VmRSS"), statusMiB("VmHWM"));
      }
    }
    peak = statusMiB("VmHWM");
  }
  fs::remove_all(out);
  first_tenth /= std::max(1, first_samples);
  last_tenth /= std::max(1, last_samples);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * count);
  state.counters["augmentations"] = count;
  state.counters["accepted_fraction"] = static_cast<double>(accepted) / count;
  state.counters["rss_first_tenth_MiB"] = first_tenth;
  state.counters["rss_last_tenth_MiB"] = last_tenth;
  state.counters["rss_last_over_first"] = last_tenth / first_tenth;
  state.counters["peak_rss_after_warmup_MiB"] = peak;
  state.counters["written_KiB_per_augmentation"] =
      static_cast<double>(written_bytes) / 1024 / count;
}
BENCHMARK(BM_SoakAugment)->Arg(75000)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
