#include "pipeline/classifier_metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pipeline {

BinaryMetrics binaryMetrics(const std::vector<double>& scores, const std::vector<int>& labels) {
  BinaryMetrics m;
  const size_t n = scores.size();
  int correct = 0, true_pos = 0, true_neg = 0;
  for (size_t i = 0; i < n; ++i) {
    const bool predicted = scores[i] >= 0.5, positive = labels[i] == 1;
    (positive ? m.positives : m.negatives) += 1;
    if (predicted == positive) {
      ++correct;
      (positive ? true_pos : true_neg) += 1;
    }
  }
  m.accuracy = n ? double(correct) / double(n) : 0.0;
  double rates = 0;
  int classes = 0;
  if (m.positives) rates += double(true_pos) / m.positives, ++classes;
  if (m.negatives) rates += double(true_neg) / m.negatives, ++classes;
  m.balanced_accuracy = classes ? rates / classes : 0.0;
  if (m.positives && m.negatives) {
    // Midranks (1-based) of the scores; AUC = (Σ ranks of positives − P(P+1)/2) / (P·N).
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), size_t(0));
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return scores[a] < scores[b]; });
    double positive_ranks = 0;
    for (size_t i = 0; i < n;) {
      size_t j = i;
      while (j + 1 < n && scores[order[j + 1]] == scores[order[i]]) ++j;
      const double rank = 0.5 * double(i + j) + 1.0;
      for (size_t k = i; k <= j; ++k)
        if (labels[order[k]] == 1) positive_ranks += rank;
      i = j + 1;
    }
    const double p = m.positives, q = m.negatives;
    m.auc = (positive_ranks - p * (p + 1) / 2) / (p * q);
  }
  return m;
}

double studentT975(int dof) {
  static const double table[30] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                   2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                   2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                   2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return 0.0;
  return dof <= 30 ? table[dof - 1] : 1.96 + 2.4 / dof;
}

augment::Interval meanInterval(const std::vector<double>& values) {
  augment::Interval r;
  r.n = int(values.size());
  if (values.empty()) return r;
  r.value = std::accumulate(values.begin(), values.end(), 0.0) / double(r.n);
  r.lo = r.hi = r.value;
  if (r.n < 2) return r;
  double ss = 0;
  for (const double v : values) ss += (v - r.value) * (v - r.value);
  const double half = studentT975(r.n - 1) * std::sqrt(ss / (r.n - 1)) / std::sqrt(double(r.n));
  r.lo = r.value - half;
  r.hi = r.value + half;
  return r;
}

}  // namespace pipeline
