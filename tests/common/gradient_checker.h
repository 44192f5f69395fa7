// A central-difference gradient checker for augment objectives (Ceres' GradientChecker in spirit):
// perturbs the transform on the left (se3.h), ±h per tangent component, and compares the numeric
// derivative of the objective's cost with its analytic 6-D gradient, reporting the worst relative
// error and where it occurred.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "augment/moved_points.h"
#include "augment/se3.h"

namespace testing_common {

struct GradientCheck {
  double worst_relative_error = 0;
  int worst_component = -1;  // 0..2 translation, 3..5 rotation
  augment::Vector6d analytic = augment::Vector6d::Zero();
  augment::Vector6d numeric = augment::Vector6d::Zero();
  double cost = 0;

  std::string describe() const {
    std::ostringstream s;
    s << "worst relative error " << worst_relative_error << " at component " << worst_component
      << "; analytic [" << analytic.transpose() << "] numeric [" << numeric.transpose() << "] cost "
      << cost;
    return s.str();
  }
};

// Relative error per component: |a − n| / max(|a|, |n|, floor). The floor keeps components whose
// true derivative is 0 from dividing roundoff by roundoff.
template <class Objective>
GradientCheck checkGradient(const Objective& objective, const augment::MovedPoints& moved,
                            const augment::RigidTransform& X, double h = 1e-6,
                            double floor = 1e-3) {
  GradientCheck check;
  const augment::TransformedPoints q(moved, X);
  objective.evaluate(q, &check.cost, &check.analytic, nullptr);
  for (int i = 0; i < 6; ++i) {
    augment::Vector6d d = augment::Vector6d::Zero();
    d[i] = h;
    double plus = 0, minus = 0;
    objective.evaluate(augment::TransformedPoints(moved, augment::perturbLeft(X, d)), &plus,
                       nullptr, nullptr);
    objective.evaluate(augment::TransformedPoints(moved, augment::perturbLeft(X, -d)), &minus,
                       nullptr, nullptr);
    check.numeric[i] = (plus - minus) / (2 * h);
    const double scale = std::max({std::abs(check.analytic[i]), std::abs(check.numeric[i]), floor});
    const double error = std::abs(check.analytic[i] - check.numeric[i]) / scale;
    if (error > check.worst_relative_error || check.worst_component < 0) {
      check.worst_relative_error = error;
      check.worst_component = i;
    }
  }
  return check;
}

}  // namespace testing_common
