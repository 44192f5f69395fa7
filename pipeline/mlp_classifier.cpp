#include "pipeline/mlp_classifier.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "augment/seeds.h"

namespace pipeline {
namespace {

// The standardized inputs, one column per example.
Eigen::MatrixXf standardized(const Eigen::MatrixXf& rows, const Eigen::VectorXf& mean,
                             const Eigen::VectorXf& inv_std) {
  return ((rows.transpose().colwise() - mean).array().colwise() * inv_std.array()).matrix();
}

struct AdamMoments {
  Eigen::MatrixXf m_w, v_w;
  Eigen::VectorXf m_b, v_b;
};

}  // namespace

Eigen::MatrixXf MlpClassifier::forward(const Eigen::MatrixXf& z,
                                       std::vector<Eigen::MatrixXf>* activations) const {
  Eigen::MatrixXf a = z;
  for (size_t l = 0; l < layers_.size(); ++l) {
    if (activations) activations->push_back(a);
    Eigen::MatrixXf next = (layers_[l].weights * a).colwise() + layers_[l].bias;
    if (l + 1 < layers_.size()) next = next.cwiseMax(0.0f);
    a = std::move(next);
  }
  return a;
}

MlpClassifier MlpClassifier::train(const Eigen::MatrixXf& inputs, const std::vector<int>& labels,
                                   const MlpSettings& s, std::uint64_t seed) {
  MlpClassifier model;
  const int n = int(inputs.rows()), d = int(inputs.cols());
  model.mean_ = inputs.colwise().mean().transpose();
  const Eigen::VectorXf var =
      (inputs.rowwise() - model.mean_.transpose()).array().square().colwise().mean().transpose();
  model.inv_std_ = var.unaryExpr([](float v) { return v > 1e-12f ? 1.0f / std::sqrt(v) : 1.0f; });

  augment::Rng rng(seed);
  int fan_in = d;
  std::vector<int> sizes = s.hidden;
  sizes.push_back(1);
  for (const int out : sizes) {
    Layer layer{Eigen::MatrixXf(out, fan_in), Eigen::VectorXf::Zero(out)};
    const double scale = std::sqrt(2.0 / fan_in);
    for (int c = 0; c < fan_in; ++c)
      for (int r = 0; r < out; ++r) layer.weights(r, c) = float(scale * rng.normal());
    model.layers_.push_back(std::move(layer));
    fan_in = out;
  }
  std::vector<AdamMoments> moments;
  for (const Layer& l : model.layers_)
    moments.push_back({Eigen::MatrixXf::Zero(l.weights.rows(), l.weights.cols()),
                       Eigen::MatrixXf::Zero(l.weights.rows(), l.weights.cols()),
                       Eigen::VectorXf::Zero(l.bias.size()), Eigen::VectorXf::Zero(l.bias.size())});

  const Eigen::MatrixXf z = standardized(inputs, model.mean_, model.inv_std_);
  std::vector<int> order;
  const int batch = std::min(s.batch, n);
  size_t next = 0;  // order is empty: the first batch draws a permutation
  Eigen::MatrixXf x(d, batch), y(1, batch);
  std::vector<Eigen::MatrixXf> activations;
  for (int step = 1; step <= s.steps; ++step) {
    for (int b = 0; b < batch; ++b) {
      if (next == order.size()) {
        order = augment::randomPermutation(n, rng);
        next = 0;
      }
      const int i = order[next++];
      x.col(b) = z.col(i);
      y(0, b) = float(labels[size_t(i)]);
    }
    activations.clear();
    const Eigen::MatrixXf logits = model.forward(x, &activations);
    // d(mean BCE)/d(logit) = (sigmoid(logit) − y) / batch.
    Eigen::MatrixXf delta =
        ((1.0f / (1.0f + (-logits.array()).exp())) - y.array()).matrix() / float(batch);
    const double c1 = 1.0 - std::pow(s.beta1, step), c2 = 1.0 - std::pow(s.beta2, step);
    const float lr = float(s.learning_rate * std::sqrt(c2) / c1);
    for (int l = int(model.layers_.size()) - 1; l >= 0; --l) {
      Layer& layer = model.layers_[size_t(l)];
      const Eigen::MatrixXf& a = activations[size_t(l)];
      const Eigen::MatrixXf grad_w = delta * a.transpose();
      const Eigen::VectorXf grad_b = delta.rowwise().sum();
      if (l > 0)
        delta = ((layer.weights.transpose() * delta).array() * (a.array() > 0.0f).cast<float>())
                    .matrix();
      AdamMoments& m = moments[size_t(l)];
      const float b1 = float(s.beta1), b2 = float(s.beta2), eps = float(s.epsilon);
      m.m_w = b1 * m.m_w + (1 - b1) * grad_w;
      m.v_w = b2 * m.v_w + (1 - b2) * grad_w.cwiseProduct(grad_w);
      m.m_b = b1 * m.m_b + (1 - b1) * grad_b;
      m.v_b = b2 * m.v_b + (1 - b2) * grad_b.cwiseProduct(grad_b);
      layer.weights.array() -= lr * m.m_w.array() / (m.v_w.array().sqrt() + eps);
      layer.bias.array() -= lr * m.m_b.array() / (m.v_b.array().sqrt() + eps);
    }
  }
  return model;
}

std::vector<double> MlpClassifier::predict(const Eigen::MatrixXf& inputs) const {
  const Eigen::MatrixXf logits = forward(standardized(inputs, mean_, inv_std_), nullptr);
  std::vector<double> p(size_t(logits.cols()));
  for (Eigen::Index i = 0; i < logits.cols(); ++i)
    p[size_t(i)] = 1.0 / (1.0 + std::exp(-double(logits(0, i))));
  return p;
}

}  // namespace pipeline
