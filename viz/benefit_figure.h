// The learning-curve figure of `augscope benefit`: balanced accuracy, AUC and accuracy of the
// held-out test set against the number of original transitions N, one line per method with its
// 95% interval over seeds as a band (render/line_chart.h).
#pragma once

#include <opencv2/core.hpp>

#include "pipeline/benefit.h"

namespace viz {

cv::Mat benefitFigure(const pipeline::BenefitResult& result);

}  // namespace viz
