// The learning-benefit classifier (pipeline/mlp_classifier.h) and its metrics
// (pipeline/classifier_metrics.h), on problems whose answers are known.
#include <gtest/gtest.h>

#include <cmath>

#include "augment/seeds.h"
#include "pipeline/classifier_metrics.h"
#include "pipeline/mlp_classifier.h"

namespace pipeline {
namespace {

// Points in [-1, 1]^8; the label is the sign of x0·x1 (XOR of two signs: not linearly separable),
// with a margin of 0.05 around the axes left out so that the problem is separable.
void xorProblem(int n, std::uint64_t seed, Eigen::MatrixXf& x, std::vector<int>& y) {
  augment::Rng rng(seed);
  x.resize(n, 8);
  y.clear();
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 8; ++c) {
      double v;
      do v = rng.uniform(-1, 1);
      while (c < 2 && std::abs(v) < 0.05);
      x(i, c) = float(v);
    }
    y.push_back(x(i, 0) * x(i, 1) > 0 ? 1 : 0);
  }
}

TEST(MlpClassifier, LearnsASeparableNonlinearProblem) {
  Eigen::MatrixXf train_x, test_x;
  std::vector<int> train_y, test_y;
  xorProblem(800, 1, train_x, train_y);
  xorProblem(2000, 2, test_x, test_y);
  MlpSettings settings;
  settings.steps = 3000;
  const MlpClassifier model = MlpClassifier::train(train_x, train_y, settings, 7);
  const BinaryMetrics m = binaryMetrics(model.predict(test_x), test_y);
  EXPECT_GT(m.accuracy, 0.95);
  EXPECT_GT(m.auc, 0.98);
  EXPECT_GT(m.positives, 900);
  EXPECT_GT(m.negatives, 900);
}

TEST(MlpClassifier, IsBitDeterministicForASeed) {
  Eigen::MatrixXf x;
  std::vector<int> y;
  xorProblem(300, 3, x, y);
  MlpSettings settings;
  settings.steps = 200;
  const auto a = MlpClassifier::train(x, y, settings, 11).predict(x);
  const auto b = MlpClassifier::train(x, y, settings, 11).predict(x);
  const auto c = MlpClassifier::train(x, y, settings, 12).predict(x);
  ASSERT_EQ(a.size(), 300u);
  EXPECT_EQ(a, b);  // exact doubles
  EXPECT_NE(a, c);
}

TEST(ClassifierMetrics, AucBalancedAccuracyAndIntervalsOnKnownCases) {
  const std::vector<int> labels{0, 0, 0, 1, 1};
  EXPECT_DOUBLE_EQ(binaryMetrics({0.1, 0.2, 0.3, 0.8, 0.9}, labels).auc, 1.0);
  EXPECT_DOUBLE_EQ(binaryMetrics({0.9, 0.8, 0.7, 0.2, 0.1}, labels).auc, 0.0);
  EXPECT_DOUBLE_EQ(binaryMetrics({0.5, 0.5, 0.5, 0.5, 0.5}, labels).auc, 0.5);
  // One positive ties one negative: 5.5 of the 6 pairs are ordered.
  EXPECT_DOUBLE_EQ(binaryMetrics({0.1, 0.2, 0.6, 0.6, 0.9}, labels).auc, 5.5 / 6);
  // Everything predicted positive: accuracy 2/5, balanced (1 + 0) / 2.
  const BinaryMetrics all = binaryMetrics({0.9, 0.9, 0.9, 0.9, 0.9}, labels);
  EXPECT_DOUBLE_EQ(all.accuracy, 0.4);
  EXPECT_DOUBLE_EQ(all.balanced_accuracy, 0.5);
  EXPECT_EQ(all.positives, 2);
  EXPECT_EQ(all.negatives, 3);
  // Mean 2, s = 1, n = 3: 2 ± 4.303 / √3.
  const augment::Interval i = meanInterval({1, 2, 3});
  EXPECT_DOUBLE_EQ(i.value, 2);
  EXPECT_NEAR(i.hi - i.value, 4.303 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(i.value - i.lo, 4.303 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(meanInterval({0.7}).lo, 0.7);
  EXPECT_NEAR(studentT975(60), 2.000, 0.002);
}

}  // namespace
}  // namespace pipeline
