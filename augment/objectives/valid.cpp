#include "augment/objectives/valid.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "augment/scene.h"

namespace augment {

ValidObjective ValidObjective::make(const ObjectiveInputs& in) {
  const ValidSettings& v = in.scene.valid;
  return v.learned ? ValidObjective(v.learned, v.threshold) : ValidObjective(v.max_tilt);
}

void ValidObjective::evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                              std::vector<PointContribution>* /*contributions*/) const {
  if (model) {
    const Vector6d x = q.X.tangent();
    Vector6d g_x;
    const double f = model->predict(x, gradient ? &g_x : nullptr);
    if (cost) *cost = std::max(threshold, f);
    if (!gradient) return;
    gradient->setZero();
    if (f <= threshold) return;
    gradient->head<3>() = g_x.head<3>();
    gradient->tail<3>() =
        leftJacobianSo3(x.tail<3>()).transpose().partialPivLu().solve(g_x.tail<3>());
    return;
  }
  const double tilt = tiltAngle(q.X.R);
  const double excess = std::max(0.0, tilt - max_tilt);
  if (cost) *cost = excess * excess;
  if (!gradient) return;
  gradient->setZero();
  if (excess <= 0) return;
  const Eigen::Vector3d u = q.X.R.col(2);
  Eigen::Vector3d axis = u.cross(Eigen::Vector3d::UnitZ());
  const double n = axis.norm();
  axis = n > 1e-12 ? Eigen::Vector3d(axis / n) : Eigen::Vector3d::UnitX();
  gradient->tail<3>() = -2.0 * excess * axis;
}

}  // namespace augment
