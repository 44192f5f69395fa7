// RigidTransform: the augmentation's decision variable X_aug, one rigid motion of everything that
// moves (rope of every state, grippers, actions), acting about the centroid c of the ORIGINAL moved
// points (fixed per example) with world-aligned axes.
//
// Conventions (every other file relies on them):
// - Tangent ξ = [t; ω], translation first (metres), then ω, a rotation vector (radians, |ω| ≤ π).
//   ξ ↦ X is the chart X(ξ) = (R = Exp(ω), t): t is the centroid's displacement, not the SE(3)
//   exponential's V(ω)·ρ.
// - Action: p' = X(p) = R (p − c) + c + t. So X_aug moves the centroid from c to c' = c + t.
// - Composition a ∘ b applies b first: (R_a R_b, R_a t_b + t_a) (SE(3) in the frame centred at c).
// - Perturbations compose on the LEFT, about the CURRENT centroid c' = c + t:
//     perturbLeft(X, δ)(p) = Exp(δω) (X(p) − c') + c' + δt,  i.e.  R ← Exp(δω) R,  t ← t + δt.
//   A point q = X(p) then has ∂q/∂δt = I and ∂q/∂δω = −[q − c']×, so a point gradient g_q adds
//   g_t += g_q and g_ω += (q − c') × g_q. Objectives report gradients in this frame, and the
//   solver's update is X ← perturbLeft(X, −step).
// - difference(a, b) is the δ with perturbLeft(a, δ) = b: [t_b − t_a; Log(R_b R_aᵀ)]. Geodesics
//   (interpolate) and distances (|difference|, 1 m ≡ 1 rad) use it, the product metric of R³ ×
//   SO(3), which is invariant under composition with rotations on either side. Its norm equals the
//   norm of the tangent of a⁻¹ ∘ b.
// - JSON matrices are 4×4, row-major, world frame: p' = M p with M = [R, c + t − R c; 0 0 0 1].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace augment {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// [w]×, the cross-product matrix: hat(w) v = w × v.
Eigen::Matrix3d hat(const Eigen::Vector3d& w);
// Rodrigues' formula, with a Taylor branch for |ω| < 1e-4.
Eigen::Matrix3d expSo3(const Eigen::Vector3d& omega);
// The rotation vector of R with angle in [0, π], through the quaternion (accurate near 0 and π).
// At exactly π the sign of the axis is whichever the quaternion conversion gives.
Eigen::Vector3d logSo3(const Eigen::Matrix3d& R);
// Left Jacobian: Exp(ω + δ) ≈ Exp(J_l(ω) δ) Exp(ω) for small δ; Taylor branch near 0.
Eigen::Matrix3d leftJacobianSo3(const Eigen::Vector3d& omega);
// The angle between R·ẑ and ẑ, in [0, π]: how far R tilts the vertical.
double tiltAngle(const Eigen::Matrix3d& R);

struct RigidTransform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  static RigidTransform identity() { return {}; }
  static RigidTransform fromTangent(const Vector6d& xi);  // (Exp(ω), t)
  Vector6d tangent() const;                               // [t; Log(R)]

  // p' = R (p − c) + c + t.
  Eigen::Vector3d apply(const Eigen::Vector3d& p, const Eigen::Vector3d& c) const {
    return R * (p - c) + c + t;
  }
  // Moves a direction (no translation).
  Eigen::Vector3d rotate(const Eigen::Vector3d& v) const { return R * v; }
  RigidTransform operator*(const RigidTransform& b) const { return {R * b.R, R * b.t + t}; }
  RigidTransform inverse() const { return {R.transpose(), -(R.transpose() * t)}; }
  // The world-frame 4×4 matrix for centroid c (see the header comment).
  Eigen::Matrix4d worldMatrix(const Eigen::Vector3d& c) const;
  // Inverse of worldMatrix for the same c (R is re-orthonormalized through a quaternion).
  static RigidTransform fromWorldMatrix(const Eigen::Matrix4d& M, const Eigen::Vector3d& c);
};

// R ← Exp(δω) R, t ← t + δt (the left perturbation about the current centroid).
RigidTransform perturbLeft(const RigidTransform& X, const Vector6d& delta);
// The δ with perturbLeft(a, δ) = b.
Vector6d difference(const RigidTransform& a, const RigidTransform& b);
// The point at fraction s ∈ [0, 1] of the geodesic from a to b: perturbLeft(a, s·difference(a, b)).
RigidTransform interpolate(const RigidTransform& a, const RigidTransform& b, double s);
// |difference(a, b)| (1 m ≡ 1 rad).
double distance(const RigidTransform& a, const RigidTransform& b);

}  // namespace augment
