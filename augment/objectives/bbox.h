// BboxObjective (the paper's L_bbox): keeps the rope inside the workspace [s−, s+].
//   cost = Σ over the recorded rope points q of every state and the axes a of
//          max(0, q_a − s+_a) + max(0, s−_a − q_a)            (metres)
//   point gradient g_q = +1 on an axis above s+, −1 below s− (0 inside), added to the 6-D gradient
//   in the left-perturbation frame (se3.h). Contributions: every violating point, kind kBbox,
//   vector −g_q.
// The densified points are not used: the box is convex, so they are inside when the recorded ones
// are.
#pragma once

#include <vector>

#include "augment/mesh.h"
#include "augment/moved_points.h"
#include "augment/objectives/contribution.h"
#include "augment/objectives/objective_inputs.h"

namespace augment {

struct BboxObjective {
  Aabb workspace;

  BboxObjective() = default;
  explicit BboxObjective(const Aabb& bounds) : workspace(bounds) {}
  static BboxObjective make(const ObjectiveInputs& in);  // the scene's workspace
  void evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                std::vector<PointContribution>* contributions) const;
};

}  // namespace augment
