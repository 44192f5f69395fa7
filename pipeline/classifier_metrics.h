// Held-out metrics of a binary classifier, and the 95% interval of a mean over seeds.
// - accuracy: share of examples whose thresholded prediction (p ≥ 0.5) equals the label;
// - balanced accuracy: the mean of the true-positive and true-negative rates (a class absent from
//   the labels drops out of the mean);
// - AUC: the Mann–Whitney probability that a random positive scores above a random negative, ties
//   counting one half (midranks); 0.5 when one class is absent.
// Intervals: mean ± t(0.975, n − 1) · s / √n over n seeds (Student's t, s the sample standard
// deviation); a single seed has lo = hi = the value.
#pragma once

#include <vector>

#include "augment/evaluation.h"

namespace pipeline {

struct BinaryMetrics {
  double accuracy = 0, balanced_accuracy = 0, auc = 0.5;
  int positives = 0, negatives = 0;
};

BinaryMetrics binaryMetrics(const std::vector<double>& scores, const std::vector<int>& labels);

// Student's t quantile t(0.975, dof) for dof ≥ 1 (table to 30, then the normal's 1.96 limit
// approached as 1.96 + 2.4 / dof).
double studentT975(int dof);

augment::Interval meanInterval(const std::vector<double>& values);

}  // namespace pipeline
