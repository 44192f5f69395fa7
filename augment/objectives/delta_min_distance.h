// DeltaMinDistanceObjective (the paper's L_Δd−): preserves the closest approach to the environment.
//   d = argmin_i SDF(p_i) over the original densified rope points of every state (fixed per
//   example) cost = |SDF(q_d) − SDF(p_d)|                                              (metres)
//   g_q_d = sign(SDF(q_d) − SDF(p_d)) ∇SDF(q_d), into the left-perturbation frame (se3.h); kind
//   kDeltaMinDistance, vector −g_q, reported when the cost is non-zero.
#pragma once

#include <vector>

#include "augment/moved_points.h"
#include "augment/objectives/contribution.h"
#include "augment/objectives/objective_inputs.h"
#include "augment/sdf.h"

namespace augment {

struct DeltaMinDistanceObjective {
  const SignedDistanceField* sdf = nullptr;
  int point = 0;              // index d into MovedPoints
  double original_sdf = 0.0;  // SDF(p_d)

  DeltaMinDistanceObjective() = default;
  DeltaMinDistanceObjective(const SignedDistanceField& field, const MovedPoints& moved);
  static DeltaMinDistanceObjective make(const ObjectiveInputs& in);
  void evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                std::vector<PointContribution>* contributions) const;
  double change(const TransformedPoints& q) const;  // SDF(q_d) − SDF(p_d), signed
};

}  // namespace augment
