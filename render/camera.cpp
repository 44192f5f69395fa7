#include "render/camera.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace render {
namespace {

// Reference directions of the orbit about unit axis up: a (azimuth 0) and b (azimuth pi/2).
void orbitBasis(const Eigen::Vector3d& up, Eigen::Vector3d* a, Eigen::Vector3d* b) {
  Eigen::Vector3d ref = Eigen::Vector3d::UnitX();
  if (std::abs(ref.dot(up)) > 0.99) ref = Eigen::Vector3d::UnitY();
  *a = (ref - ref.dot(up) * up).normalized();
  *b = up.cross(*a);
}

}  // namespace

Camera::Camera(int width, int height, const Eigen::Matrix3d& K, const Eigen::Isometry3d& X_CW,
               double near, double far)
    : width_(width), height_(height), K_(K), X_CW_(X_CW), near_(near), far_(far) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("camera size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is not positive");
  }
  if (!(near > 0 && far > near)) throw std::invalid_argument("camera needs 0 < near < far");
}

Camera Camera::lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                      const Eigen::Vector3d& up, double fov_y_deg, int width, int height) {
  const Eigen::Vector3d forward = target - eye;
  if (forward.norm() < 1e-12) throw std::invalid_argument("camera eye equals its target");
  if (!(fov_y_deg > 0 && fov_y_deg < 180)) {
    throw std::invalid_argument("camera fov_y " + std::to_string(fov_y_deg) +
                                " deg is not in (0, 180)");
  }
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d right = z.cross(up);
  if (right.norm() < 1e-9 * std::max(1.0, up.norm())) {
    throw std::invalid_argument("camera up is parallel to the viewing direction");
  }
  const Eigen::Vector3d x = right.normalized();
  const Eigen::Vector3d y = z.cross(x);  // down in the image
  Eigen::Matrix3d R_WC;
  R_WC.col(0) = x;
  R_WC.col(1) = y;
  R_WC.col(2) = z;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = R_WC;
  X_WC.translation() = eye;

  const double f = 0.5 * height / std::tan(0.5 * fov_y_deg * M_PI / 180.0);
  Eigen::Matrix3d K;
  K << f, 0, 0.5 * (width - 1), 0, f, 0.5 * (height - 1), 0, 0, 1;
  // Near/far from the eye-target distance: wide enough for a workspace-sized scene around target.
  const double d = forward.norm();
  return Camera(width, height, K, X_WC.inverse(), std::min(0.01, 0.05 * d), 100.0 * d + 10.0);
}

Camera Camera::orbit(const Eigen::Vector3d& target, double azimuth, double elevation,
                     double distance, const Eigen::Vector3d& up, double fov_y_deg, int width,
                     int height) {
  if (!(distance > 0)) throw std::invalid_argument("orbit distance must be positive");
  const Eigen::Vector3d u = up.normalized();
  Eigen::Vector3d a, b;
  orbitBasis(u, &a, &b);
  const Eigen::Vector3d dir =
      std::cos(elevation) * (std::cos(azimuth) * a + std::sin(azimuth) * b) +
      std::sin(elevation) * u;
  return lookAt(target + distance * dir, target, u, fov_y_deg, width, height);
}

Camera Camera::orthographicLookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                  const Eigen::Vector3d& up, double view_height, double near,
                                  double far, int width, int height) {
  if (!(view_height > 0)) throw std::invalid_argument("orthographic view height must be positive");
  const Camera pinhole = lookAt(eye, target, up, 60, width, height);
  Eigen::Matrix3d K = pinhole.K();
  K(0, 0) = K(1, 1) = height / view_height;
  Camera c(width, height, K, pinhole.X_CW(), near, far);
  c.orthographic_ = true;
  return c;
}

Eigen::Vector3d Camera::orbitParameters(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                        const Eigen::Vector3d& up) {
  const Eigen::Vector3d u = up.normalized();
  Eigen::Vector3d a, b;
  orbitBasis(u, &a, &b);
  const Eigen::Vector3d v = eye - target;
  const double d = v.norm();
  return {std::atan2(v.dot(b), v.dot(a)), std::asin(std::clamp(v.dot(u) / d, -1.0, 1.0)), d};
}

Camera Camera::scaled(double s) const {
  if (!(s > 0)) throw std::invalid_argument("camera scale must be positive");
  const int w = static_cast<int>(std::lround(width_ * s));
  const int h = static_cast<int>(std::lround(height_ * s));
  // Scale about pixel corners: continuous coordinate u + 0.5 scales by the actual size ratio.
  const double sx = static_cast<double>(w) / width_, sy = static_cast<double>(h) / height_;
  Eigen::Matrix3d K = K_;
  K(0, 0) *= sx;
  K(0, 1) *= sx;
  K(1, 1) *= sy;
  K(0, 2) = (K_(0, 2) + 0.5) * sx - 0.5;
  K(1, 2) = (K_(1, 2) + 0.5) * sy - 0.5;
  Camera c(w, h, K, X_CW_, near_, far_);
  c.orthographic_ = orthographic_;
  return c;
}

std::optional<Eigen::Vector2d> Camera::project(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_C = X_CW_ * p_W;
  if (p_C.z() <= near_) return std::nullopt;
  const Eigen::Vector3d q = orthographic_
                                ? Eigen::Vector3d(K_ * Eigen::Vector3d(p_C.x(), p_C.y(), 1))
                                : Eigen::Vector3d(K_ * (p_C / p_C.z()));
  return Eigen::Vector2d(q.x(), q.y());
}

Eigen::Matrix4f Camera::projectionMatrix() const {
  // Window coordinates put pixel centres at half integers; OpenCV puts them at integers. Image row
  // v is drawn into GL row v (y_ndc grows with v), so glReadPixels returns rows top-down: x_ndc = 2
  // (u + 0.5) / w - 1, y_ndc = 2 (v + 0.5) / h - 1.
  const double w = width_, h = height_, n = near_, f = far_;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  if (orthographic_) {  // the same map with x and y not divided by z, and z linear in [n, f]
    P(0, 0) = 2 * K_(0, 0) / w;
    P(0, 1) = 2 * K_(0, 1) / w;
    P(0, 3) = 2 * (K_(0, 2) + 0.5) / w - 1;
    P(1, 1) = 2 * K_(1, 1) / h;
    P(1, 3) = 2 * (K_(1, 2) + 0.5) / h - 1;
    P(2, 2) = 2 / (f - n);
    P(2, 3) = -(f + n) / (f - n);
    P(3, 3) = 1;
    return P.cast<float>();
  }
  P(0, 0) = 2 * K_(0, 0) / w;
  P(0, 1) = 2 * K_(0, 1) / w;
  P(0, 2) = 2 * (K_(0, 2) + 0.5) / w - 1;
  P(1, 1) = 2 * K_(1, 1) / h;
  P(1, 2) = 2 * (K_(1, 2) + 0.5) / h - 1;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2 * f * n / (f - n);
  P(3, 2) = 1;
  return P.cast<float>();
}

CameraExport exportCamera(const Camera& camera) {
  CameraExport e;
  e.width = camera.width();
  e.height = camera.height();
  e.K = camera.K();
  e.X_CW = camera.X_CW().matrix();
  e.near = camera.near();
  e.far = camera.far();
  return e;
}

}  // namespace render
