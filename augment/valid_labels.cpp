#include "augment/valid_labels.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "augment/seeds.h"

namespace augment {

SignedDistanceField freeSpaceSdf() {
  // A 2×2×2 grid of large values; outside it the SDF grows with distance (sdf.h), so it is never
  // near the rope radius anywhere.
  SignedDistanceField sdf;
  sdf.origin = Eigen::Vector3d::Zero();
  sdf.resolution = 1.0;
  sdf.dims = Eigen::Vector3i(2, 2, 2);
  sdf.values.assign(8, 100.0f);
  sdf.lipschitz = lipschitzBounds(sdf);
  return sdf;
}

namespace {

Eigen::Vector3d centroidOf(const Points& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) c += p;
  return c / static_cast<double>(points.size());
}

double meanDistance(const Points& a, const Points& b) {
  double sum = 0;
  for (size_t j = 0; j < a.size(); ++j) sum += (a[j] - b[j]).norm();
  return sum / static_cast<double>(a.size());
}

}  // namespace

std::vector<ValidTestState> validTestStates(const SignedDistanceField& free,
                                            const RopeSimSettings& settings,
                                            const std::array<int, 2>& held,
                                            const std::vector<Example>& examples, int count) {
  struct Pair {
    const Example* example;
    size_t action;
  };
  std::vector<Pair> pairs;
  for (const Example& e : examples)
    for (size_t a = 0; a < e.actions.size(); ++a) pairs.push_back({&e, a});
  std::vector<ValidTestState> states;
  if (pairs.empty() || count <= 0) return states;
  count = std::min<int>(count, static_cast<int>(pairs.size()));
  for (int k = 0; k < count; ++k) {
    const Pair& p = pairs[static_cast<size_t>(k) * pairs.size() / count];
    ValidTestState s;
    s.source = p.example->name + "#" + std::to_string(p.action);
    // Settle for twice the simulator's usual limit: the start should be at rest in free space.
    s.rope = settleRope(free, settings, p.example->states[p.action].rope, held,
                        2 * settings.max_settle_time);
    s.grippers = {s.rope[held[0]], s.rope[held[1]]};
    s.action = p.example->actions[p.action];
    s.result = simulateAction(free, settings, s.rope, s.grippers, s.action, held);
    s.centroid = centroidOf(s.rope);
    states.push_back(std::move(s));
  }
  return states;
}

std::vector<RigidTransform> sampleValidTransforms(std::uint64_t seed, int count) {
  Rng rng(splitmix64(seed ^ fnv1a64("learn-valid")));
  std::vector<RigidTransform> out;
  out.reserve(count);
  for (int i = 0; i < count; ++i) {
    Vector6d xi;
    for (int a = 0; a < 3; ++a) xi[a] = rng.uniform(-0.25, 0.25);
    const double scale = rng.uniform01();
    for (int a = 3; a < 6; ++a) xi[a] = scale * rng.uniform(-M_PI, M_PI);
    // Canonical: the same rotation with |ω| ≤ π, so the model's input is T.tangent().
    out.push_back(RigidTransform::fromTangent(RigidTransform::fromTangent(xi).tangent()));
  }
  return out;
}

double validLabel(const SignedDistanceField& free, const RopeSimSettings& settings,
                  const std::array<int, 2>& held, const ValidTestState& state,
                  const RigidTransform& X) {
  const Eigen::Vector3d& c = state.centroid;
  Points rope(state.rope.size());
  for (size_t j = 0; j < rope.size(); ++j) rope[j] = X.apply(state.rope[j], c);
  const std::array<Eigen::Vector3d, 2> grippers = {X.apply(state.grippers[0], c),
                                                   X.apply(state.grippers[1], c)};
  Action action;
  for (int k = 0; k < 2; ++k) action.grippers[k] = X.apply(state.action.grippers[k], c);
  const Points moved = simulateAction(free, settings, rope, grippers, action, held);
  Points expected(state.result.size());
  for (size_t j = 0; j < expected.size(); ++j) expected[j] = X.apply(state.result[j], c);
  return meanDistance(expected, moved);
}

namespace {

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j);
    i = j + 1;
  }
  return r;
}

struct Errors {
  double rmse = 0, mae = 0;
};

Errors errorsOf(const ValidModel& model, const std::vector<Vector6d>& x,
                const std::vector<double>& y, size_t begin, size_t end) {
  Errors e;
  for (size_t i = begin; i < end; ++i) {
    const double d = model.predict(x[i]) - y[i];
    e.rmse += d * d;
    e.mae += std::abs(d);
  }
  const double n = static_cast<double>(end - begin);
  e.rmse = std::sqrt(e.rmse / n);
  e.mae /= n;
  return e;
}

nlohmann::json distribution(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto q = [&](double f) { return v[static_cast<size_t>(f * (v.size() - 1) + 0.5)]; };
  double mean = 0, var = 0;
  for (double y : v) mean += y;
  mean /= v.size();
  for (double y : v) var += (y - mean) * (y - mean);
  return {{"mean", mean},     {"std", std::sqrt(var / v.size())},
          {"min", v.front()}, {"p10", q(0.1)},
          {"p50", q(0.5)},    {"p90", q(0.9)},
          {"max", v.back()}};
}

}  // namespace

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  const double mean = 0.5 * (n - 1);
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean);
    saa += (ra[i] - mean) * (ra[i] - mean);
    sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

ValidFit learnValidModel(const std::vector<Vector6d>& inputs, const std::vector<double>& labels,
                         int centers, const nlohmann::json& summary) {
  const size_t n = inputs.size();
  AUGSCOPE_CHECK(n >= 20 && labels.size() == n, "n=%zu labels=%zu", n, labels.size());
  const size_t n_train = n * 70 / 100, n_fit = n * 85 / 100;
  const std::vector<Vector6d> train_x(inputs.begin(), inputs.begin() + n_train);
  const std::vector<double> train_y(labels.begin(), labels.begin() + n_train);

  // Model selection on the validation split. ℓ_t is allowed to be large: in free space the label
  // does not depend on translation, and a long ℓ_t lets the model ignore it.
  ValidModelHyper best;
  double best_rmse = INFINITY;
  for (double lt : {10.0, 30.0, 100.0})
    for (double lr : {0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0})
      for (double lambda : {1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-4}) {
        const ValidModelHyper h{lt, lr, lambda};
        const double rmse =
            errorsOf(fitValidModel(train_x, train_y, h, centers), inputs, labels, n_train, n_fit)
                .rmse;
        if (rmse < best_rmse) {
          best_rmse = rmse;
          best = h;
        }
      }

  ValidFit fit;
  fit.train = static_cast<int>(n_train);
  fit.validation = static_cast<int>(n_fit - n_train);
  fit.test = static_cast<int>(n - n_fit);
  fit.model =
      fitValidModel(std::vector<Vector6d>(inputs.begin(), inputs.begin() + n_fit),
                    std::vector<double>(labels.begin(), labels.begin() + n_fit), best, centers);
  const Errors test = errorsOf(fit.model, inputs, labels, n_fit, n);
  std::vector<double> predicted, truth(labels.begin() + n_fit, labels.end());
  for (size_t i = n_fit; i < n; ++i) predicted.push_back(fit.model.predict(inputs[i]));
  fit.test_rmse = test.rmse;
  fit.test_mae = test.mae;
  fit.test_spearman = spearman(predicted, truth);
  const nlohmann::json test_labels = distribution(truth);
  fit.test_label_std = test_labels.at("std").get<double>();

  nlohmann::json training = summary;
  training["split"] = {{"train", fit.train}, {"validation", fit.validation}, {"test", fit.test}};
  training["centers"] = fit.model.centers().size();
  training["validation_rmse"] = best_rmse;
  training["test"] = {{"rmse", fit.test_rmse},
                      {"mae", fit.test_mae},
                      {"spearman", fit.test_spearman},
                      {"labels", test_labels}};
  training["labels"] = distribution(labels);
  fit.model.training = training;
  return fit;
}

}  // namespace augment
