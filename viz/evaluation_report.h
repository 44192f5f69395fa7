// The summary half of `augscope evaluate`: from the scored examples to the written outputs
// (evaluation.csv/json, examples.csv, resim_histogram.png, map.png, worst.txt) and the printed
// tables. Shared by `evaluate` and by `merge` of evaluate shards, so both write the same bytes from
// the same scores.
#pragma once

#include <string>
#include <vector>

#include "augment/evaluation.h"
#include "augment/scene.h"
#include "viz/evaluate_runs.h"

namespace viz {

// The order of the rows; also the bootstrap stream of each (seed + its position here).
extern const std::vector<std::string> kMethodOrder;

// scored: in the command's order (each original once, in run order, then every run's
// augmentations in run order). bounds: the first run's transform bounds (for coverage). Uses
// options.out, seed, bootstrap, worst and include_rejected. Returns the text the command prints.
std::string writeEvaluation(const std::vector<augment::ScoredExample>& scored,
                            const augment::TransformBounds& bounds, const augment::Scene& scene,
                            const EvaluateOptions& options);

}  // namespace viz
