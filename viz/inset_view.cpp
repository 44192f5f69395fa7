#include "viz/inset_view.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "viz/contact_marks.h"

namespace viz {
namespace {

// The horizontal part of v, normalized; `fallback` when v is (nearly) vertical.
Eigen::Vector3d horizontal(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d h(v.x(), v.y(), 0);
  return h.norm() > 1e-6 ? Eigen::Vector3d(h.normalized()) : fallback;
}

// The rope's horizontal principal axis (largest spread in x, y).
Eigen::Vector3d horizontalAxis(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p.head<2>();
  mean /= double(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector2d d = p.head<2>() - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);  // the largest eigenvalue's
  return {axis.x(), axis.y(), 0};
}

}  // namespace

InsetView parseInsetView(const std::string& text) {
  if (text == "off") return InsetView::kOff;
  if (text == "auto") return InsetView::kAuto;
  if (text == "top") return InsetView::kTop;
  if (text == "side") return InsetView::kSide;
  if (text == "front") return InsetView::kFront;
  throw core::InputError("--inset is '" + text + "', expected off, auto, top, side or front");
}

InsetCamera insetCamera(InsetView view, const std::vector<std::vector<Eigen::Vector3d>>& rope,
                        const augment::SignedDistanceField& sdf, double threshold,
                        const render::Camera& main, int width, int height) {
  std::vector<Eigen::Vector3d> points;
  for (const auto& state : rope) points.insert(points.end(), state.begin(), state.end());
  if (points.empty()) throw std::invalid_argument("an inset needs a rope");
  const Eigen::Matrix3d R_WC = main.X_WC().linear();
  const Eigen::Vector3d forward = horizontal(R_WC.col(2), Eigen::Vector3d::UnitY());

  std::string why;
  if (view == InsetView::kAuto) {
    int on_faces = 0, on_sides = 0;
    for (const ContactMark& m : contactMarks(sdf, rope, threshold)) {
      (m.support == Support::kSide ? on_sides : on_faces) += 1;
    }
    view = on_faces + on_sides == 0 ? InsetView::kTop
           : on_faces >= on_sides   ? InsetView::kSide
                                    : InsetView::kTop;
    why = on_faces + on_sides == 0 ? ": no contact"
          : on_faces >= on_sides   ? ": " + std::to_string(on_faces) + " on faces"
                                   : ": " + std::to_string(on_sides) + " on walls";
  }
  Eigen::Vector3d look, up;  // viewing direction and the world direction shown upwards
  std::string name;
  switch (view) {
    case InsetView::kTop:
      look = -Eigen::Vector3d::UnitZ();
      up = forward;
      name = "top";
      break;
    case InsetView::kSide: {
      Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(horizontalAxis(points));
      if (across.dot(forward) < 0) across = -across;  // seen from the main camera's side
      look = across.normalized();
      up = Eigen::Vector3d::UnitZ();
      name = "side";
      break;
    }
    default:
      look = forward;
      up = Eigen::Vector3d::UnitZ();
      name = "front";
      break;
  }

  // Frame the rope: its extent across the view, with a margin; the near plane just in front of it.
  const Eigen::Vector3d right = look.cross(up).normalized(), down = look.cross(right);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d q(p.dot(right), p.dot(down), p.dot(look));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double aspect = double(width) / height;
  const double view_height =
      std::max({hi.y() - lo.y(), (hi.x() - lo.x()) / aspect, 0.05}) * 1.3 + 0.04;
  constexpr double kStandOff = 10, kInFront = 0.05, kBehind = 2;
  const Eigen::Vector3d target = centre.x() * right + centre.y() * down + centre.z() * look;
  const Eigen::Vector3d eye = target - kStandOff * look;
  const double rope_near = kStandOff - (centre.z() - lo.z());
  const double rope_far = kStandOff + (hi.z() - centre.z());
  return {render::Camera::orthographicLookAt(eye, target, up, view_height, rope_near - kInFront,
                                             rope_far + kBehind, width, height),
          name + ", orthographic" + why};
}

}  // namespace viz
