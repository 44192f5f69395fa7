#include "augment/objectives/bbox.h"

#include "augment/scene.h"

namespace augment {

BboxObjective BboxObjective::make(const ObjectiveInputs& in) {
  return BboxObjective(in.scene.workspace);
}

void BboxObjective::evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                             std::vector<PointContribution>* contributions) const {
  double total = 0;
  if (gradient) gradient->setZero();
  for (const int i : q.moved->rope) {
    const Eigen::Vector3d& p = q.points[i];
    Eigen::Vector3d g_q = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a) {
      if (p[a] > workspace.max[a]) {
        total += p[a] - workspace.max[a];
        g_q[a] = 1;
      } else if (p[a] < workspace.min[a]) {
        total += workspace.min[a] - p[a];
        g_q[a] = -1;
      }
    }
    if (g_q.isZero()) continue;
    if (gradient) addPointGradient(q, i, g_q, gradient);
    if (contributions) contributions->push_back({i, ContributionKind::kBbox, -g_q});
  }
  if (cost) *cost = total;
}

}  // namespace augment
