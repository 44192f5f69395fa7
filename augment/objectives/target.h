// TargetObjective (the paper's L_U): pulls X toward the uniformly drawn target X_target, which is
// what makes augmentations diverse.
//   Δ = difference(X, X_target) = [t_target − t; Log(R_target Rᵀ)]   (the tangent of X⁻¹∘X_target
//   up
//       to a rotation of its translation part; same norm, metric 1 m ≡ 1 rad, see se3.h)
//   cost = ½ |Δ|²
//   gradient (left perturbation about c', se3.h) = −Δ. For the rotation this is exact, not a small-
//   angle approximation: d/dδω ½|Log(Exp(φ) Exp(−δω))|² = −J_l(φ)⁻¹ φ = −φ, because J_l(φ)φ = φ.
// No per-point contributions. The solver does not descend on it; it steps along the geodesic
// instead (solver.h). It is evaluated for the trace and the final costs.
#pragma once

#include <vector>

#include "augment/moved_points.h"
#include "augment/objectives/contribution.h"
#include "augment/objectives/objective_inputs.h"
#include "augment/se3.h"

namespace augment {

struct TargetObjective {
  RigidTransform target;

  TargetObjective() = default;
  // Identity until the solver sets the target.
  static TargetObjective make(const ObjectiveInputs&) { return {}; }
  explicit TargetObjective(const RigidTransform& X_target) : target(X_target) {}
  void evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                std::vector<PointContribution>* contributions) const;
};

}  // namespace augment
