// RunData: an augmentation run (augmentations.json) together with everything needed to draw any
// step of it without re-running the method: its scene (meshes, SDF, robot), the original example
// and the original moved points rebuilt from it (augment/moved_points.h), which the trace's
// transforms and point contributions refer to. Glue for `render`, `video` and `view`.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "augment/moved_points.h"
#include "augment_pipeline.h"

namespace app {

struct RunData {
  std::filesystem::path file;  // the augmentations.json read
  augment::AugmentationRun run;
  std::shared_ptr<const SceneResources> resources;
  augment::Example original;
  augment::MovedPoints moved;  // of `original`, in the run's layout
};

struct RunSource {
  std::string run;      // augmentations.json or the folder holding it
  std::string scene;    // override; empty: the scene the run's augmented examples name
  std::string example;  // override; empty: the run's "source" (as written, then from the folder)
  std::string cache;    // SDF cache folder; empty: the default
};

// Loads and cross-checks a run: the rebuilt moved points must match the run's layout and centroid
// (else the example or scene is not the one the run was made from). Throws InputError naming the
// file and the problem.
RunData loadRunData(const RunSource& source);

// The augmentation with this index (InputError listing the valid range otherwise).
const augment::AugmentationResult& augmentationAt(const RunData& data, int index);
// The runs an argument names: a run file, a run folder, or a batch folder (one run per sub-folder,
// sorted). Throws InputError when it holds none.
std::vector<std::filesystem::path> runFilesIn(const std::string& given);

// An augmentation named by its index or by "accepted" / "rejected" (the first such one).
const augment::AugmentationResult& augmentationNamed(const RunData& data, const std::string& name);

// A step index into an augmentation's trace: a number, or "first", "middle", "last", or "peak"
// (the step where the weighted descent cost Σ β L was highest); negative numbers count from the end
// (-1 = last). Throws InputError for an empty trace (run without
// --trace or by the Gaussian baseline) or an index out of range.
int resolveStep(const augment::AugmentationResult& r, const std::string& step);

}  // namespace app
