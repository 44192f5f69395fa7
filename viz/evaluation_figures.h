// The figures of `augscope evaluate`: histograms of the re-simulation error per method
// (render/histogram.h) and a top-down map of where each method's used ropes ended up over the
// environment (one rendered panel per method, the originals drawn thin and dark in every panel).
// Glue: every number drawn comes from the scored examples.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "augment/evaluation.h"
#include "augment/scene.h"

namespace viz {

// The colour that marks a method in every figure.
Eigen::Vector3f methodColor(const std::string& method);

// methods: in display order; examples: all scored examples (only used ones are drawn).
cv::Mat resimHistogramFigure(const std::vector<std::string>& methods,
                             const std::vector<augment::ScoredExample>& examples);
cv::Mat topDownMapFigure(const augment::Scene& scene, const std::vector<std::string>& methods,
                         const std::vector<augment::ScoredExample>& examples,
                         int panel_width = 640);

}  // namespace viz
