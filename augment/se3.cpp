#include "augment/se3.h"

#include <cmath>

namespace augment {

namespace {
constexpr double kSmallAngle = 1e-4;  // below this the Taylor series to θ⁴ are exact in doubles
}

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

Eigen::Matrix3d expSo3(const Eigen::Vector3d& omega) {
  const double theta2 = omega.squaredNorm();
  const double theta = std::sqrt(theta2);
  double a, b;  // sinθ/θ and (1 − cosθ)/θ²
  if (theta < kSmallAngle) {
    a = 1.0 - theta2 / 6.0 + theta2 * theta2 / 120.0;
    b = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  const Eigen::Matrix3d W = hat(omega);
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

Eigen::Vector3d logSo3(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // angle in [0, π]
  const Eigen::Vector3d v = q.vec();
  const double n = v.norm();
  const double w = q.w();
  // ω = (2 atan2(n, w) / n) v; for small n, 2 atan(n/w)/n = 2/w − 2n²/(3w³) + O(n⁴).
  double scale;
  if (n < 1e-8) {
    scale = 2.0 / w - 2.0 * n * n / (3.0 * w * w * w);
  } else {
    scale = 2.0 * std::atan2(n, w) / n;
  }
  return scale * v;
}

Eigen::Matrix3d leftJacobianSo3(const Eigen::Vector3d& omega) {
  const double theta2 = omega.squaredNorm();
  const double theta = std::sqrt(theta2);
  double b, c;  // (1 − cosθ)/θ² and (θ − sinθ)/θ³
  if (theta < kSmallAngle) {
    b = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
    c = 1.0 / 6.0 - theta2 / 120.0 + theta2 * theta2 / 5040.0;
  } else {
    b = (1.0 - std::cos(theta)) / theta2;
    c = (theta - std::sin(theta)) / (theta2 * theta);
  }
  const Eigen::Matrix3d W = hat(omega);
  return Eigen::Matrix3d::Identity() + b * W + c * W * W;
}

double tiltAngle(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d u = R.col(2);  // R ẑ
  return std::atan2(std::hypot(u.x(), u.y()), u.z());
}

RigidTransform RigidTransform::fromTangent(const Vector6d& xi) {
  return {expSo3(xi.tail<3>()), xi.head<3>()};
}

Vector6d RigidTransform::tangent() const {
  Vector6d xi;
  xi << t, logSo3(R);
  return xi;
}

Eigen::Matrix4d RigidTransform::worldMatrix(const Eigen::Vector3d& c) const {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = R;
  M.topRightCorner<3, 1>() = c + t - R * c;
  return M;
}

RigidTransform RigidTransform::fromWorldMatrix(const Eigen::Matrix4d& M, const Eigen::Vector3d& c) {
  RigidTransform X;
  X.R =
      Eigen::Quaterniond(Eigen::Matrix3d(M.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
  X.t = Eigen::Vector3d(M.topRightCorner<3, 1>()) - c + X.R * c;
  return X;
}

RigidTransform perturbLeft(const RigidTransform& X, const Vector6d& delta) {
  return {expSo3(delta.tail<3>()) * X.R, X.t + delta.head<3>()};
}

Vector6d difference(const RigidTransform& a, const RigidTransform& b) {
  Vector6d d;
  d << b.t - a.t, logSo3(b.R * a.R.transpose());
  return d;
}

RigidTransform interpolate(const RigidTransform& a, const RigidTransform& b, double s) {
  if (s >= 1.0) return b;
  return perturbLeft(a, s * difference(a, b));
}

double distance(const RigidTransform& a, const RigidTransform& b) {
  return difference(a, b).norm();
}

}  // namespace augment
