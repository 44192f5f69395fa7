// ValidObjective (the paper's L_valid): a cost of the transform alone that is high for transforms
// that are always invalid. Default rule: a rope hanging between two grippers under gravity must not
// be tilted sideways, so rotations about horizontal axes beyond max_tilt cost; rotation about the
// vertical is free.
//   u = R ẑ, tilt = ∠(u, ẑ) = atan2(|u × ẑ|, u_z)   (radians, se3.h tiltAngle)
//   e = max(0, tilt − max_tilt),  cost = e²          (rad²)
//   gradient: translation 0; rotation (left perturbation, se3.h) 2e ∂tilt/∂δω with
//   ∂tilt/∂δω = −(u × ẑ)/|u × ẑ|, from d(ẑ·u) = δω·(u × ẑ). At tilt = π the axis is undefined and
//   the x axis is used. No per-point contributions.
// A learned model f(T) (the original's MLP) would replace the rule with cost max(threshold, f(T))
// and ∇f; ValidSettings already carries `model` and `threshold` for it; it is not implemented yet,
// and a scene that names a model is rejected by the solver's setup (makeObjectives).
#pragma once

#include <vector>

#include "augment/moved_points.h"
#include "augment/objectives/contribution.h"

namespace augment {

struct ValidObjective {
  double max_tilt = 0.35;

  ValidObjective() = default;
  explicit ValidObjective(double max_tilt_rad) : max_tilt(max_tilt_rad) {}
  void evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                std::vector<PointContribution>* contributions) const;
};

}  // namespace augment
