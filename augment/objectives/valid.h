// ValidObjective (the paper's L_valid): a cost of the transform alone that is high for transforms
// that are always invalid. Default rule: a rope hanging between two grippers under gravity must not
// be tilted sideways, so rotations about horizontal axes beyond max_tilt cost; rotation about the
// vertical is free.
//   u = R ẑ, tilt = ∠(u, ẑ) = atan2(|u × ẑ|, u_z)   (radians, se3.h tiltAngle)
//   e = max(0, tilt − max_tilt),  cost = e²          (rad²)
//   gradient: translation 0; rotation (left perturbation, se3.h) 2e ∂tilt/∂δω with
//   ∂tilt/∂δω = −(u × ẑ)/|u × ẑ|, from d(ẑ·u) = δω·(u × ẑ). At tilt = π the axis is undefined and
//   the x axis is used. No per-point contributions.
// With a learned model f (valid_model.h, scene.valid.model) the rule is replaced by
//   cost = max(threshold, f(x)),  x = [t; ω] = X.tangent()   (metres of predicted rope error)
//   gradient (left perturbation, se3.h): 0 while f ≤ threshold, else analytic by the chain rule:
//   t ← t + δt gives ∂/∂δt = ∂f/∂t; R ← Exp(δω) R gives ω' = Log(Exp(δω) Exp(ω)) ≈ ω + J_l(ω)⁻¹ δω,
//   so ∂/∂δω = J_l(ω)⁻ᵀ ∂f/∂ω. J_l is invertible for |ω| ≤ π; at |ω| = π, Log jumps, and so may f.
#pragma once

#include <memory>
#include <vector>

#include "augment/moved_points.h"
#include "augment/objectives/contribution.h"
#include "augment/objectives/objective_inputs.h"
#include "augment/valid_model.h"

namespace augment {

struct ValidObjective {
  double max_tilt = 0.35;
  std::shared_ptr<const ValidModel> model;  // null: the tilt rule
  double threshold = 0.1;

  ValidObjective() = default;
  explicit ValidObjective(double max_tilt_rad) : max_tilt(max_tilt_rad) {}
  ValidObjective(std::shared_ptr<const ValidModel> learned, double threshold_m)
      : model(std::move(learned)), threshold(threshold_m) {}
  // The scene's learned model when it has one (scene.valid.learned), else the tilt rule.
  static ValidObjective make(const ObjectiveInputs& in);
  void evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                std::vector<PointContribution>* contributions) const;
};

}  // namespace augment
