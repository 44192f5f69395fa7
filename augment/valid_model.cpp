#include "augment/valid_model.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "augment/json_reader.h"
#include "core/input_error.h"

namespace augment {

ValidModel::ValidModel(Vector6d mean, Vector6d stddev, const ValidModelHyper& hyper, double bias,
                       std::vector<Vector6d> centers, std::vector<double> weights)
    : mean_(std::move(mean)),
      std_(std::move(stddev)),
      hyper_(hyper),
      bias_(bias),
      centers_(std::move(centers)),
      weights_(std::move(weights)) {
  precompute();
}

void ValidModel::precompute() {
  for (int a = 0; a < 6; ++a) {
    const double length = a < 3 ? hyper_.length_translation : hyper_.length_rotation;
    inv_scale_[a] = 1.0 / (std_[a] * length);
  }
  centers_scaled_.resize(6 * centers_.size());
  for (size_t m = 0; m < centers_.size(); ++m) {
    for (int a = 0; a < 6; ++a) {
      const double length = a < 3 ? hyper_.length_translation : hyper_.length_rotation;
      centers_scaled_[6 * m + a] = centers_[m][a] / length;
    }
  }
}

double ValidModel::predict(const Vector6d& x, Vector6d* gradient) const {
  double u[6];
  for (int a = 0; a < 6; ++a) u[a] = (x[a] - mean_[a]) * inv_scale_[a];
  double f = bias_;
  double g[6] = {0, 0, 0, 0, 0, 0};
  const double* c = centers_scaled_.data();
  for (size_t m = 0; m < weights_.size(); ++m, c += 6) {
    double d[6], r2 = 0;
    for (int a = 0; a < 6; ++a) {
      d[a] = u[a] - c[a];
      r2 += d[a] * d[a];
    }
    const double wk = weights_[m] * std::exp(-0.5 * r2);
    f += wk;
    for (int a = 0; a < 6; ++a) g[a] -= wk * d[a];
  }
  if (gradient) {
    for (int a = 0; a < 6; ++a) (*gradient)[a] = g[a] * inv_scale_[a];
  }
  return f;
}

ValidModel fitValidModel(const std::vector<Vector6d>& inputs, const std::vector<double>& labels,
                         const ValidModelHyper& hyper, int centers) {
  const int n = static_cast<int>(inputs.size());
  AUGSCOPE_CHECK(n >= 2 && labels.size() == inputs.size() && centers >= 1, "n=%d labels=%zu M=%d",
                 n, labels.size(), centers);
  const int m = std::min(centers, n);
  Vector6d mean = Vector6d::Zero(), var = Vector6d::Zero();
  for (const Vector6d& x : inputs) mean += x;
  mean /= n;
  for (const Vector6d& x : inputs) var += (x - mean).cwiseAbs2();
  Vector6d stddev = (var / n).cwiseSqrt();
  for (int a = 0; a < 6; ++a)
    if (!(stddev[a] > 1e-12)) stddev[a] = 1;  // a constant input: any scale works
  double bias = 0;
  for (double y : labels) bias += y;
  bias /= n;

  // Centres in standardized units; the kernel on u = z / ℓ.
  std::vector<Vector6d> c(m);
  for (int i = 0; i < m; ++i) c[i] = (inputs[i] - mean).cwiseQuotient(stddev);
  Eigen::MatrixXd K_nm(n, m), K_mm(m, m);
  Eigen::VectorXd y(n);
  auto kernel = [&](const Vector6d& z, const Vector6d& cz) {
    double r2 = 0;
    for (int a = 0; a < 6; ++a) {
      const double length = a < 3 ? hyper.length_translation : hyper.length_rotation;
      const double d = (z[a] - cz[a]) / length;
      r2 += d * d;
    }
    return std::exp(-0.5 * r2);
  };
  for (int i = 0; i < n; ++i) {
    const Vector6d z = (inputs[i] - mean).cwiseQuotient(stddev);
    for (int j = 0; j < m; ++j) K_nm(i, j) = kernel(z, c[j]);
    y[i] = labels[i] - bias;
  }
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) K_mm(i, j) = kernel(c[i], c[j]);
  // λ is relative to n so one λ suits any sample count; the jitter keeps K_mm's near-duplicate
  // centres from making the system singular.
  Eigen::MatrixXd A = K_nm.transpose() * K_nm + (hyper.lambda * n) * K_mm;
  A.diagonal().array() += 1e-9 * n;
  const Eigen::VectorXd w = A.ldlt().solve(K_nm.transpose() * y);
  return ValidModel(mean, stddev, hyper, bias, c, std::vector<double>(w.data(), w.data() + m));
}

namespace {

nlohmann::json vec6(const Vector6d& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

Vector6d readVec6(const JsonReader& j) {
  const std::vector<double> v = j.numbers();
  if (v.size() != 6) j.fail("has " + std::to_string(v.size()) + " values, expected 6");
  Vector6d out;
  for (int a = 0; a < 6; ++a) out[a] = v[a];
  return out;
}

}  // namespace

nlohmann::json validModelToJson(const ValidModel& model) {
  nlohmann::json centers = nlohmann::json::array();
  for (const Vector6d& c : model.centers()) centers.push_back(vec6(c));
  return {{"format", kValidModelFormat},
          {"version", kValidModelVersion},
          {"input_size", 6},
          {"parameterization", kValidModelParameterization},
          {"kernel", "rbf"},
          {"standardization", {{"mean", vec6(model.mean())}, {"std", vec6(model.stddev())}}},
          {"length_scales", {model.hyper().length_translation, model.hyper().length_rotation}},
          {"ridge_lambda", model.hyper().lambda},
          {"bias", model.bias()},
          {"centers", centers},
          {"weights", model.weights()},
          {"training", model.training}};
}

ValidModel loadValidModel(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw core::InputError(path, "validity model file not found");
  const nlohmann::json doc = readJsonFile(path);
  const JsonReader root(doc, path);
  if (!doc.is_object()) root.fail("is not a JSON object, expected a validity model");
  root.allowOnly({"format", "version", "input_size", "parameterization", "kernel",
                  "standardization", "length_scales", "ridge_lambda", "bias", "centers", "weights",
                  "training"});
  if (root.at("format").string() != kValidModelFormat)
    root.at("format").fail(std::string("is not \"") + kValidModelFormat + "\"");
  if (root.at("version").integer() != kValidModelVersion)
    root.at("version").fail("is " + std::to_string(root.at("version").integer()) + ", expected " +
                            std::to_string(kValidModelVersion));
  if (root.at("input_size").integer() != 6)
    root.at("input_size")
        .fail("is " + std::to_string(root.at("input_size").integer()) +
              ", expected 6 (translation xyz, rotation vector)");
  if (root.at("parameterization").string() != kValidModelParameterization)
    root.at("parameterization").fail(std::string("is not \"") + kValidModelParameterization + "\"");
  if (root.at("kernel").string() != "rbf") root.at("kernel").fail("is not \"rbf\"");
  const JsonReader standardization = root.at("standardization");
  standardization.allowOnly({"mean", "std"});
  const Vector6d mean = readVec6(standardization.at("mean"));
  const Vector6d stddev = readVec6(standardization.at("std"));
  for (int a = 0; a < 6; ++a)
    if (!(stddev[a] > 0)) standardization.at("std").fail("must be positive");
  const std::vector<double> lengths = root.at("length_scales").numbers();
  if (lengths.size() != 2)
    root.at("length_scales").fail("has " + std::to_string(lengths.size()) + " values, expected 2");
  if (!(lengths[0] > 0 && lengths[1] > 0)) root.at("length_scales").fail("must be positive");
  ValidModelHyper hyper{lengths[0], lengths[1], root.at("ridge_lambda").number()};
  const JsonReader centers_json = root.at("centers");
  std::vector<Vector6d> centers;
  for (size_t i = 0; i < centers_json.size(); ++i) centers.push_back(readVec6(centers_json[i]));
  const std::vector<double> weights = root.at("weights").numbers();
  if (centers.empty()) centers_json.fail("is empty");
  if (weights.size() != centers.size()) {
    root.at("weights").fail("has " + std::to_string(weights.size()) + " values, expected " +
                            std::to_string(centers.size()) + " (one per centre)");
  }
  ValidModel model(mean, stddev, hyper, root.at("bias").number(), std::move(centers), weights);
  if (root.has("training")) model.training = doc.at("training");
  model.file = path;
  return model;
}

void saveValidModel(const ValidModel& model, const std::filesystem::path& path) {
  writeFileAtomically(path, validModelToJson(model).dump(1) + "\n");
}

}  // namespace augment
