// RunData: an augmentation run (augmentations.json) together with everything needed to draw any
// step of it without re-running the method: its scene (meshes, SDF, robot), the original example
// and the original moved points rebuilt from it (augment/moved_points.h), which the trace's
// transforms and point contributions refer to. Glue for `render`, `video`, `view`, `inspect` and
// `evaluate`. Commands over many runs pass a SceneCache, so a batch folder's scene (meshes, SDF,
// robot) is loaded once rather than once per run.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "augment/moved_points.h"
#include "pipeline/augment_pipeline.h"

namespace pipeline {

struct RunData {
  std::filesystem::path file;  // the augmentations.json read
  augment::AugmentationRun run;
  std::shared_ptr<const SceneResources> resources;
  augment::Example original;
  std::filesystem::path original_file;  // the recording `original` was read from
  augment::MovedPoints moved;           // of `original`, in the run's layout
};

struct RunSource {
  std::string run;      // augmentations.json or the folder holding it
  std::string scene;    // override; empty: the scene the run's augmented examples name
  std::string example;  // override; empty: the run's "source" (as written, then from the folder)
  std::string cache;    // SDF cache folder; empty: the default
  // Recompute each step's costs and contributions from a compact trace (trace_replay.h); off for
  // readers that need no trace.
  bool replay = true;
};

// The scenes loaded so far, keyed by (canonical scene file, SDF cache folder): runs naming one
// scene through different relative paths share it. A shared scene's `file` is the path it was
// first loaded by (runs of one batch folder all name it the same way).
class SceneCache {
 public:
  std::shared_ptr<const SceneResources> get(const std::filesystem::path& scene_file,
                                            const std::string& cache_dir);
  size_t size() const { return scenes_.size(); }

 private:
  std::map<std::pair<std::filesystem::path, std::string>, std::shared_ptr<const SceneResources>>
      scenes_;
};

// Loads and cross-checks a run: the rebuilt moved points must match the run's layout and centroid
// (else the example or scene is not the one the run was made from), and a compact trace must
// replay to the final costs the run recorded. Throws core::InputError naming
// the file and the problem. The second form takes its scene from (and adds it to) `scenes`.
RunData loadRunData(const RunSource& source);
RunData loadRunData(const RunSource& source, SceneCache& scenes);

// The augmentations.json an argument names: the file, or the one in the folder (core::InputError
// when there is none).
std::filesystem::path runFile(const std::string& given);

// The original example of a run read from run_file: "source" as written (relative to the working
// folder of the run that wrote it), else relative to the run's folder and its parents.
// core::InputError naming run_file when none exists.
std::filesystem::path runSourceFile(const std::filesystem::path& run_file,
                                    const augment::AugmentationRun& run);
// The scene the run's augmented examples name (core::InputError for a run without augmentations).
std::filesystem::path runSceneFile(const std::filesystem::path& run_file,
                                   const augment::AugmentationRun& run);

// The augmentation with this index (core::InputError listing the valid range otherwise).
const augment::AugmentationResult& augmentationAt(const RunData& data, int index);
// The runs an argument names: a run file, a run folder, or a batch folder (one run per sub-folder,
// sorted). Throws core::InputError when it holds none.
std::vector<std::filesystem::path> runFilesIn(const std::string& given);

// An augmentation named by its index or by "accepted" / "rejected" (the first such one).
const augment::AugmentationResult& augmentationNamed(const RunData& data, const std::string& name);

// A step index into an augmentation's trace: a number, or "first", "middle", "last", or "peak"
// (the step where the weighted descent cost Σ β L was highest); negative numbers count from the end
// (-1 = last). Throws core::InputError for an empty trace (run without
// --trace or by the Gaussian baseline) or an index out of range.
int resolveStep(const augment::AugmentationResult& r, const std::string& step);

}  // namespace pipeline
