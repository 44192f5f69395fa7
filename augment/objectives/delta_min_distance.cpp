#include "augment/objectives/delta_min_distance.h"

#include <cmath>
#include <limits>

#include "augment/scene.h"

namespace augment {

DeltaMinDistanceObjective DeltaMinDistanceObjective::make(const ObjectiveInputs& in) {
  return DeltaMinDistanceObjective(in.sdf, in.moved);
}

DeltaMinDistanceObjective::DeltaMinDistanceObjective(const SignedDistanceField& field,
                                                     const MovedPoints& moved)
    : sdf(&field), original_sdf(std::numeric_limits<double>::infinity()) {
  for (const int i : moved.dense) {
    const double d = field.value(moved.points[i]);
    if (d < original_sdf) {
      original_sdf = d;
      point = i;
    }
  }
}

void DeltaMinDistanceObjective::evaluate(const TransformedPoints& q, double* cost,
                                         Vector6d* gradient,
                                         std::vector<PointContribution>* contributions) const {
  Eigen::Vector3d grad_sdf;
  const double delta = sdf->value(q.points[point], &grad_sdf) - original_sdf;
  if (cost) *cost = std::abs(delta);
  if (gradient) gradient->setZero();
  if (delta == 0) return;
  const Eigen::Vector3d g_q = (delta > 0 ? 1.0 : -1.0) * grad_sdf;
  if (gradient) addPointGradient(q, point, g_q, gradient);
  if (contributions) contributions->push_back({point, ContributionKind::kDeltaMinDistance, -g_q});
}

double DeltaMinDistanceObjective::change(const TransformedPoints& q) const {
  return sdf->value(q.points[point]) - original_sdf;
}

}  // namespace augment
