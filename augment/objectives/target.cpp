#include "augment/objectives/target.h"

namespace augment {

void TargetObjective::evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                               std::vector<PointContribution>* /*contributions*/) const {
  const Vector6d delta = difference(q.X, target);
  if (cost) *cost = 0.5 * delta.squaredNorm();
  if (gradient) *gradient = -delta;
}

}  // namespace augment
