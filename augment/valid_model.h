// ValidModel: the learned validity model f(T) of the paper's L_valid, a smooth regression from the
// augmentation transform to the rope error that re-simulating the transformed motion produces
// (metres; labels from valid_labels.h). ValidObjective uses it as cost max(threshold, f(T)).
//
// Input (parameterization "tangent_t_omega"): x = [t; ω] ∈ R⁶, the tangent of se3.h's chart:
// t the displacement of the rope centroid (metres, world axes), then ω = Log(R) the rotation vector
// about the centroid (radians, |ω| ≤ π, world axes).
//
// Model: kernel ridge regression with a Gaussian (RBF) kernel, subset of regressors (M centres, a
// subset of the training inputs), on standardized inputs z_a = (x_a − mean_a) / std_a:
//   f(x) = bias + Σ_m w_m k(z, c_m),   k(z, c) = exp(−½ Σ_a ((z_a − c_a) / ℓ_a)²)
// with one length scale for the translation axes (ℓ_t) and one for the rotation axes (ℓ_r).
// Fitting minimizes |K_nm w − (y − bias)|² + λ wᵀ K_mm w (bias = mean label), so the normal
// equations are M×M; ℓ_t, ℓ_r and λ are picked on a validation split (fitValidModel).
// Prediction and gradient cost O(6M): one exp per centre, so M stays at a few hundred.
//
// File: JSON {"format": "augscope-valid-model", "version": 1, "input_size": 6,
// "parameterization": "tangent_t_omega", "kernel": "rbf", "standardization": {"mean", "std"},
// "length_scales": [ℓ_t, ℓ_r], "ridge_lambda", "bias", "centers": [[6]...], "weights": [...],
// "training": {...}} (summary of the fit, kept verbatim; see learnValidModel in valid_labels.h).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "augment/se3.h"

namespace augment {

inline constexpr const char* kValidModelFormat = "augscope-valid-model";
inline constexpr int kValidModelVersion = 1;
inline constexpr const char* kValidModelParameterization = "tangent_t_omega";

struct ValidModelHyper {
  double length_translation = 1.0;  // ℓ_t, in standardized units
  double length_rotation = 0.5;     // ℓ_r, in standardized units
  double lambda = 1e-3;             // ridge
};

class ValidModel {
 public:
  ValidModel() = default;
  ValidModel(Vector6d mean, Vector6d stddev, const ValidModelHyper& hyper, double bias,
             std::vector<Vector6d> centers, std::vector<double> weights);

  // f(x) for x = [t; ω]; fills ∂f/∂x when gradient is non-null. No allocation.
  double predict(const Vector6d& x, Vector6d* gradient = nullptr) const;
  // f(T) with x = T.tangent().
  double predict(const RigidTransform& X) const { return predict(X.tangent()); }

  const Vector6d& mean() const { return mean_; }
  const Vector6d& stddev() const { return std_; }
  const ValidModelHyper& hyper() const { return hyper_; }
  double bias() const { return bias_; }
  const std::vector<Vector6d>& centers() const { return centers_; }
  const std::vector<double>& weights() const { return weights_; }

  nlohmann::json training;     // the fit summary, written and read verbatim
  std::filesystem::path file;  // where it was loaded from (empty if fitted in memory)

 private:
  void precompute();

  Vector6d mean_ = Vector6d::Zero(), std_ = Vector6d::Ones();
  ValidModelHyper hyper_;
  double bias_ = 0;
  std::vector<Vector6d> centers_;  // standardized inputs
  std::vector<double> weights_;
  // Precomputed: u = (x − mean) ∘ inv_scale_ is z / ℓ; centres_scaled_ are the centres in u units.
  Vector6d inv_scale_ = Vector6d::Ones();
  std::vector<double> centers_scaled_;  // 6 per centre
};

// Fits f on (inputs, labels) with the given hyperparameters; `centers` = how many of the first
// inputs become centres (the inputs are random draws, so the first M are a random subset).
ValidModel fitValidModel(const std::vector<Vector6d>& inputs, const std::vector<double>& labels,
                         const ValidModelHyper& hyper, int centers);

nlohmann::json validModelToJson(const ValidModel& model);
// Reads a model file; throws core::InputError naming the file: missing, malformed JSON, another
// format or version, input_size ≠ 6, another parameterization, non-finite or inconsistent numbers.
ValidModel loadValidModel(const std::filesystem::path& path);
// Writes through a temporary file and rename.
void saveValidModel(const ValidModel& model, const std::filesystem::path& path);

}  // namespace augment
