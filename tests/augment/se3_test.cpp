// se3: exp/log round trips at fixed tangents (0, 1e-9, near π, large), numeric vs analytic
// Jacobians, and the action/matrix/perturbation conventions stated in se3.h.
#include "augment/se3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace augment {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<Eigen::Vector3d> fixedRotationVectors() {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.81).normalized();
  return {
      Eigen::Vector3d::Zero(),
      Eigen::Vector3d(1e-9, 0, 0),
      1e-9 * axis,
      1e-5 * axis,  // inside the Taylor branch
      2e-4 * axis,  // just outside it
      0.3 * axis,
      Eigen::Vector3d(0, 0, 1.5),
      2.5 * axis,
      (kPi - 1e-6) * axis,
      (kPi - 1e-9) * axis,
      (kPi - 1e-9) * Eigen::Vector3d::UnitX(),
      (kPi - 1e-9) * Eigen::Vector3d(1, 1, 0).normalized(),
  };
}

bool isRotation(const Eigen::Matrix3d& R, double tol) {
  return (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < tol &&
         std::abs(R.determinant() - 1.0) < tol;
}

TEST(Se3, ExpIsARotationAndLogInvertsIt) {
  for (const Eigen::Vector3d& w : fixedRotationVectors()) {
    const Eigen::Matrix3d R = expSo3(w);
    EXPECT_TRUE(isRotation(R, 1e-14)) << w.transpose();
    const Eigen::Vector3d back = logSo3(R);
    // Near π the rotation angle is ill-conditioned through R (dθ ~ dR / sin θ): 1e-9 from π the
    // matrix entries carry ~1e-16 / 1e-9 relative information about the angle, so allow 1e-7 there.
    const double tol = w.norm() > 3.0 ? 1e-7 : 1e-14 * std::max(1.0, w.norm());
    EXPECT_LT((back - w).norm(), tol) << "w = " << w.transpose() << " log = " << back.transpose();
    EXPECT_LT((expSo3(back) - R).norm(), 1e-14) << w.transpose();
  }
}

TEST(Se3, ExpMatchesEigenAngleAxis) {
  for (const Eigen::Vector3d& w : fixedRotationVectors()) {
    if (w.norm() == 0) continue;
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    EXPECT_LT((expSo3(w) - expected).norm(), 1e-15) << w.transpose();
  }
}

TEST(Se3, LogOfLargeAnglesGivesAnEquivalentRotationWithinPi) {
  const Eigen::Vector3d axis = Eigen::Vector3d(-0.2, 0.9, 0.1).normalized();
  for (const double angle : {kPi, kPi + 0.3, 5.0, 2 * kPi - 0.1, 7.0}) {
    const Eigen::Matrix3d R = expSo3(angle * axis);
    const Eigen::Vector3d w = logSo3(R);
    EXPECT_LE(w.norm(), kPi + 1e-12) << angle;
    EXPECT_LT((expSo3(w) - R).norm(), 1e-14) << angle;
  }
  // At exactly π either sign of the axis is the same rotation.
  const Eigen::Vector3d w = logSo3(expSo3(kPi * axis));
  EXPECT_NEAR(w.norm(), kPi, 1e-12);
  EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, 1e-12);
}

TEST(Se3, LeftJacobianMatchesCentralDifferences) {
  for (const Eigen::Vector3d& w : fixedRotationVectors()) {
    if (w.norm() > 3.0) continue;  // J_l is fine there, but log near π is too ill-conditioned
    const Eigen::Matrix3d J = leftJacobianSo3(w);
    const double h = 1e-6;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(a);
      // Exp(w + d) Exp(w)⁻¹ = Exp(J d + O(h²)).
      const Eigen::Vector3d plus = logSo3(expSo3(w + d) * expSo3(w).transpose());
      const Eigen::Vector3d minus = logSo3(expSo3(w - d) * expSo3(w).transpose());
      const Eigen::Vector3d numeric = (plus - minus) / (2 * h);
      // Central differences: truncation O(h²) ≈ 1e-12, roundoff ε/h ≈ 1e-10.
      EXPECT_LT((numeric - J.col(a)).norm(), 1e-8) << "w = " << w.transpose() << " axis " << a;
    }
  }
}

TEST(Se3, TangentRoundTripAndWorldMatrix) {
  const Eigen::Vector3d c(0.1, 0.8, 0.3);
  for (const Eigen::Vector3d& w : fixedRotationVectors()) {
    Vector6d xi;
    xi << 0.1, -0.2, 0.05, w;
    const RigidTransform X = RigidTransform::fromTangent(xi);
    const double tol = w.norm() > 3.0 ? 1e-7 : 1e-14;
    EXPECT_LT((X.tangent() - xi).norm(), tol) << xi.transpose();

    const Eigen::Matrix4d M = X.worldMatrix(c);
    const Eigen::Vector3d p(0.4, 0.5, 0.2);
    const Eigen::Vector3d expected = X.R * (p - c) + c + X.t;
    EXPECT_LT((X.apply(p, c) - expected).norm(), 1e-15);
    EXPECT_LT(((M * p.homogeneous()).head<3>() - expected).norm(), 1e-15);
    EXPECT_LT((X.apply(c, c) - (c + X.t)).norm(), 1e-15) << "the centroid moves by t";
    const RigidTransform Y = RigidTransform::fromWorldMatrix(M, c);
    EXPECT_LT((Y.R - X.R).norm(), 1e-14);
    EXPECT_LT((Y.t - X.t).norm(), 1e-14);
  }
}

TEST(Se3, CompositionAndInverse) {
  Vector6d a, b;
  a << 0.1, 0.2, -0.3, 0.4, -0.1, 0.7;
  b << -0.05, 0.3, 0.1, -0.6, 0.2, 0.1;
  const RigidTransform A = RigidTransform::fromTangent(a), B = RigidTransform::fromTangent(b);
  const Eigen::Vector3d c(0.2, 0.7, 0.1), p(0.5, -0.1, 0.9);
  EXPECT_LT(((A * B).apply(p, c) - A.apply(B.apply(p, c), c)).norm(), 1e-15);
  const RigidTransform I = A * A.inverse();
  EXPECT_LT((I.R - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_LT(I.t.norm(), 1e-15);
  // |difference| equals the norm of the tangent of A⁻¹ ∘ B (se3.h).
  EXPECT_NEAR(distance(A, B), (A.inverse() * B).tangent().norm(), 1e-14);
}

TEST(Se3, PerturbLeftActsAboutTheCurrentCentroid) {
  Vector6d xi, delta;
  xi << 0.1, 0.2, -0.3, 0.4, -0.1, 0.7;
  delta << 0.01, -0.02, 0.03, 0.2, 0.1, -0.3;
  const RigidTransform X = RigidTransform::fromTangent(xi);
  const Eigen::Vector3d c(0.2, 0.7, 0.1), p(0.5, -0.1, 0.9);
  const Eigen::Vector3d q = X.apply(p, c), c_now = c + X.t;
  const Eigen::Vector3d expected = expSo3(delta.tail<3>()) * (q - c_now) + c_now + delta.head<3>();
  EXPECT_LT((perturbLeft(X, delta).apply(p, c) - expected).norm(), 1e-15);
  // ∂q/∂δω = −[q − c']×, numerically.
  const double h = 1e-6;
  for (int a = 0; a < 3; ++a) {
    Vector6d d = Vector6d::Zero();
    d[3 + a] = h;
    const Eigen::Vector3d numeric =
        (perturbLeft(X, d).apply(p, c) - perturbLeft(X, -d).apply(p, c)) / (2 * h);
    const Eigen::Vector3d analytic = -hat(q - c_now).col(a);
    EXPECT_LT((numeric - analytic).norm(), 1e-9) << a;  // O(h²) truncation, ε/h roundoff
  }
}

TEST(Se3, DifferenceInterpolateAndDistance) {
  Vector6d a, b;
  a << 0.1, 0.2, -0.3, 0.4, -0.1, 0.7;
  b << -0.05, 0.3, 0.1, -0.6, 0.2, 0.1;
  const RigidTransform A = RigidTransform::fromTangent(a), B = RigidTransform::fromTangent(b);
  const RigidTransform B2 = perturbLeft(A, difference(A, B));
  EXPECT_LT((B2.R - B.R).norm(), 1e-14);
  EXPECT_LT((B2.t - B.t).norm(), 1e-15);
  const RigidTransform mid = interpolate(A, B, 0.5);
  EXPECT_NEAR(distance(A, mid), 0.5 * distance(A, B), 1e-13);
  EXPECT_NEAR(distance(mid, B), 0.5 * distance(A, B), 1e-13);
  // Stepping 1/(K − k) of the remaining way for k = 0 … K−1 ends exactly at B.
  RigidTransform X = A;
  for (int k = 0; k < 5; ++k) X = interpolate(X, B, 1.0 / (5 - k));
  EXPECT_LT(distance(X, B), 1e-15);
  // Whereas the original's fixed 1/5 covers 1 − 0.8⁵ ≈ 67% of the way.
  X = A;
  for (int k = 0; k < 5; ++k) X = interpolate(X, B, 0.2);
  EXPECT_NEAR(distance(A, X) / distance(A, B), 1 - std::pow(0.8, 5), 1e-12);
}

TEST(Se3, TiltAngleIgnoresYaw) {
  EXPECT_NEAR(tiltAngle(expSo3(Eigen::Vector3d(0, 0, 2.0))), 0.0, 1e-15);
  EXPECT_NEAR(tiltAngle(expSo3(Eigen::Vector3d(0.3, 0, 0))), 0.3, 1e-15);
  EXPECT_NEAR(tiltAngle(expSo3(Eigen::Vector3d(0, -0.7, 0))), 0.7, 1e-15);
  EXPECT_NEAR(tiltAngle(expSo3(Eigen::Vector3d(kPi, 0, 0))), kPi, 1e-15);
  // Yaw after tilt keeps the tilt.
  EXPECT_NEAR(tiltAngle(expSo3(Eigen::Vector3d(0, 0, 1.0)) * expSo3(Eigen::Vector3d(0.4, 0, 0))),
              0.4, 1e-15);
}

}  // namespace
}  // namespace augment
