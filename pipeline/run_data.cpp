#include "pipeline/run_data.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "augment/descent_cost.h"
#include "augment/trace_replay.h"
#include "core/input_error.h"

namespace pipeline {
namespace fs = std::filesystem;

fs::path runFile(const std::string& given) {
  if (given.empty()) throw core::InputError("no run given, expected augmentations.json or DIR");
  fs::path p = given;
  if (fs::is_directory(p)) p /= "augmentations.json";
  if (!fs::exists(p)) throw core::InputError(p, "does not exist");
  return p;
}

namespace {

fs::path sourceFile(const RunData& d, const std::string& override_path) {
  if (!override_path.empty()) return override_path;
  return runSourceFile(d.file, d.run);
}

fs::path sceneFile(const RunData& d, const std::string& override_path) {
  if (!override_path.empty()) return override_path;
  return runSceneFile(d.file, d.run);
}

}  // namespace

fs::path runSourceFile(const fs::path& run_file, const augment::AugmentationRun& run) {
  const fs::path source = run.source;
  if (source.is_absolute() || fs::exists(source)) return source;
  for (fs::path dir = fs::absolute(run_file).parent_path(); !dir.empty(); dir = dir.parent_path()) {
    if (fs::exists(dir / source)) return dir / source;
    if (dir == dir.parent_path()) break;
  }
  throw core::InputError(
      run_file, "source example '" + source.string() + "' not found; pass it with --example");
}

fs::path runSceneFile(const fs::path& run_file, const augment::AugmentationRun& run) {
  if (run.augmentations.empty()) throw core::InputError(run_file, "holds no augmentations");
  return augment::scenePathOf(run.augmentations.front().augmented, run_file);
}

std::vector<fs::path> runFilesIn(const std::string& given) {
  const fs::path p = given;
  if (fs::is_regular_file(p) || fs::exists(p / "augmentations.json")) return {p};
  if (!fs::is_directory(p)) throw core::InputError(p, "does not exist");
  std::vector<fs::path> runs;
  for (const auto& entry : fs::directory_iterator(p)) {
    if (fs::exists(entry.path() / "augmentations.json")) runs.push_back(entry.path());
  }
  std::sort(runs.begin(), runs.end());
  if (runs.empty()) {
    throw core::InputError(p, "holds no augmentations.json, nor folders that do");
  }
  return runs;
}

std::shared_ptr<const SceneResources> SceneCache::get(const fs::path& scene_file,
                                                      const std::string& cache_dir) {
  std::error_code ec;
  fs::path key = fs::weakly_canonical(scene_file, ec);
  if (ec) key = fs::absolute(scene_file).lexically_normal();
  std::shared_ptr<const SceneResources>& resources = scenes_[{key, cache_dir}];
  if (!resources) resources = loadSceneResources(scene_file, cache_dir);
  return resources;
}

RunData loadRunData(const RunSource& source) {
  SceneCache scenes;
  return loadRunData(source, scenes);
}

RunData loadRunData(const RunSource& source, SceneCache& scenes) {
  RunData d;
  d.file = runFile(source.run);
  d.run = augment::loadAugmentations(d.file);
  d.resources = scenes.get(sceneFile(d, source.scene), source.cache);
  const fs::path example_file = sourceFile(d, source.example);
  d.original = loadExampleFor(example_file, *d.resources);
  d.original_file = example_file;

  // Cross-checks: a run drawn over the wrong example or scene would put every arrow on the wrong
  // point, silently.
  const augment::AugmentationRun& run = d.run;
  if (d.original.name != run.example_name) {
    throw core::InputError(example_file, "is example '" + d.original.name + "', but " +
                                             d.file.string() + " augments '" + run.example_name +
                                             "'");
  }
  d.moved = augment::collectMovedPoints(d.original, run.layout.points_per_segment);
  const augment::MovedPointLayout& l = d.moved.layout;
  if (l.states != run.layout.states || l.rope_points != run.layout.rope_points) {
    throw core::InputError(example_file, "has " + std::to_string(l.states) + " states of " +
                                             std::to_string(l.rope_points) +
                                             " points, but the run's trace has " +
                                             std::to_string(run.layout.states) + " of " +
                                             std::to_string(run.layout.rope_points));
  }
  if ((d.moved.centroid - run.centroid).norm() > 1e-6) {
    throw core::InputError(example_file,
                           "is not the example the run was made from (its centroid differs)");
  }
  const augment::Scene& scene = d.resources->scene;
  const augment::Aabb& w = run.settings.workspace;
  if ((w.min - scene.workspace.min).norm() > 1e-9 || (w.max - scene.workspace.max).norm() > 1e-9 ||
      std::abs(run.settings.rope_radius - scene.rope.radius) > 1e-12) {
    throw core::InputError(scene.file, "is not the scene " + d.file.string() +
                                           " was made with (workspace or rope differ)");
  }
  if (run.compact_trace && source.replay) {
    const augment::Scene settings = augment::sceneWithRunSettings(scene, run.settings);
    augment::TraceReplay replay(settings, d.resources->sdf, d.moved,
                                d.resources->robot ? &*d.resources->robot : nullptr);
    replay.checked = run.recorded;
    for (augment::AugmentationResult& r : d.run.augmentations)
      augment::replayTrace(replay, r, d.file);
  }
  return d;
}

const augment::AugmentationResult& augmentationAt(const RunData& data, int index) {
  for (const augment::AugmentationResult& r : data.run.augmentations) {
    if (r.index == index) return r;
  }
  throw core::InputError(data.file, "has no augmentation " + std::to_string(index) +
                                        " (it has 0.." +
                                        std::to_string(data.run.augmentations.size() - 1) + ")");
}

const augment::AugmentationResult& augmentationNamed(const RunData& data, const std::string& name) {
  if (name == "accepted" || name == "rejected") {
    for (const augment::AugmentationResult& r : data.run.augmentations) {
      if (r.accepted() == (name == "accepted")) return r;
    }
    throw core::InputError(data.file, "has no " + name + " augmentation");
  }
  char* end = nullptr;
  const long index = std::strtol(name.c_str(), &end, 10);
  if (name.empty() || *end != '\0') {
    throw core::InputError("--aug is '" + name + "', expected an index, accepted or rejected");
  }
  return augmentationAt(data, static_cast<int>(index));
}

int resolveStep(const augment::AugmentationResult& r, const std::string& step) {
  const int n = static_cast<int>(r.trace.steps.size());
  if (n == 0) {
    throw core::InputError("augmentation " + std::to_string(r.index) +
                           " has no trace (run `augscope augment` without --no-trace, method "
                           "optimize)");
  }
  if (step == "first") return 0;
  if (step == "middle") return n / 2;
  if (step == "last") return n - 1;
  if (step == "peak") {
    int peak = 0;
    double highest = -1;
    for (int i = 0; i < n; ++i) {
      const double cost = augment::descentWeightedCost(r.trace.steps[i].objectives);
      if (cost > highest) highest = cost, peak = i;
    }
    return peak;
  }
  char* end = nullptr;
  const long value = std::strtol(step.c_str(), &end, 10);
  if (step.empty() || *end != '\0') {
    throw core::InputError("step '" + step + "' is not a number, first, middle, last or peak");
  }
  const long resolved = value < 0 ? n + value : value;
  if (resolved < 0 || resolved >= n) {
    throw core::InputError("step " + step + " is out of range: augmentation " +
                           std::to_string(r.index) + " has steps 0.." + std::to_string(n - 1));
  }
  return static_cast<int>(resolved);
}

}  // namespace pipeline
