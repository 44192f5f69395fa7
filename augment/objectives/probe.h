// ProbeObjective: a test objective, registered only in builds with AUGSCOPE_TEST_OBJECTIVE
// (objective_list.h), with weight 0 so that it changes no result. It shows that an objective added
// through the list alone reaches the trace, the figures and the gradient test.
//   cost = ½ mean over the recorded rope points of |q_i − p_i|²   (how far the rope moved)
//   point gradient g_q = (q_i − p_i) / N, summed into the left-perturbation frame (se3.h) by
//   addPointGradient. No per-point contributions: its figures draw the rigid motion.
#pragma once

#include <vector>

#include "augment/moved_points.h"
#include "augment/objectives/contribution.h"
#include "augment/objectives/objective_inputs.h"

namespace augment {

struct ProbeObjective {
  static ProbeObjective make(const ObjectiveInputs&) { return {}; }
  void evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                std::vector<PointContribution>* /*contributions*/) const {
    const MovedPoints& moved = *q.moved;
    const double n = static_cast<double>(moved.rope.size());
    double total = 0;
    if (gradient) gradient->setZero();
    for (const int i : moved.rope) {
      const Eigen::Vector3d d = q.points[i] - moved.points[i];
      total += 0.5 * d.squaredNorm() / n;
      if (gradient) addPointGradient(q, i, d / n, gradient);
    }
    if (cost) *cost = total;
  }
};

}  // namespace augment
