// MlpClassifier: a small binary classifier for the learning-benefit experiment
// (pipeline/benefit.h). A multilayer perceptron: inputs standardized by the training set's
// per-feature mean and standard deviation (features with std < 1e-6 are only centred), ReLU hidden
// layers, one sigmoid output p = P(y = 1 | x). Trained by Adam (Kingma & Ba, bias-corrected
// moments) on the mean binary cross-entropy of minibatches; every epoch visits the examples in a
// fresh seeded shuffle. Weights start He-normal (N(0, 2 / fan_in)), biases at 0. Float32 Eigen
// matrices with examples as columns, one thread, draws from augment::Rng: training is a pure
// function of (inputs, labels, settings, seed), the same bits on the same build.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace pipeline {

struct MlpSettings {
  std::vector<int> hidden{64, 64};  // units per hidden layer
  int steps = 1500;                 // Adam steps (minibatches) in total
  int batch = 64;                   // examples per minibatch (all when fewer)
  double learning_rate = 1e-3;
  double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;
};

class MlpClassifier {
 public:
  // inputs: one row per example; labels 0 or 1, one per row.
  static MlpClassifier train(const Eigen::MatrixXf& inputs, const std::vector<int>& labels,
                             const MlpSettings& settings, std::uint64_t seed);
  // P(y = 1) for every row.
  std::vector<double> predict(const Eigen::MatrixXf& inputs) const;

 private:
  struct Layer {
    Eigen::MatrixXf weights;  // out × in
    Eigen::VectorXf bias;
  };
  // The last layer's pre-activations (1 × columns) for standardized columns; keeps every layer's
  // activations in `activations` when given (for the backward pass).
  Eigen::MatrixXf forward(const Eigen::MatrixXf& z,
                          std::vector<Eigen::MatrixXf>* activations) const;

  Eigen::VectorXf mean_, inv_std_;
  std::vector<Layer> layers_;
};

}  // namespace pipeline
