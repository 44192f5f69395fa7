// ContactSolver: part 1 of an augmentation (solver.h) that keeps the original's contacts and
// their support, and stops at the edge of the feasible set instead of following the target.
//
// Math (left perturbations δ = [δt; δω] about the current centroid c', se3.h):
// 1. Gravity and contacts. A rope at rest under gravity stays at rest under the motions that
//    commute with gravity: translations and rotations about the vertical (the 4-D subgroup G);
//    a tilt about a horizontal axis leaves it out of equilibrium (it swings and re-settles, which
//    re-simulation rejects), so the target is projected onto G first. Contacts: the densified
//    rope points p_i with SDF(p_i) < θ (occupied), with unit normals
//    n_i = ∇SDF(p_i). Their distances change to first order by J_i δ, J_i = [n_iᵀ, ((p_i − c) ×
//    n_i)ᵀ]. With the metric S = diag(1, 1, 1, ℓ, ℓ, ℓ) (ℓ = RMS distance of the moved points from
//    c, so a rotation moves points about as far as the same number of metres), the blocked
//    directions are the right singular vectors v_k of J S⁻¹ G with σ_k² / N > kBlockedShare
//    (N = densified rope points): moving along them changes the distance of a noticeable share
//    of the points. The target ξ_T = X_target.tangent() is projected onto the rest of G:
//      ξ_P = S⁻¹ G (I − V_b V_bᵀ) Gᵀ S ξ_T.
//    A rope resting on a top face keeps x, y and yaw; one hanging free keeps x, y, z and yaw.
// 2. Path: X moves along the geodesic from identity to X_P = Exp(ξ_P) in `path_steps` equal
//    increments. After each, Gauss–Newton corrects X on the residuals
//      r_occ,i  = the occupancy objective's per-point hinge (lost contact SDF(q) − θ, new contact
//                 θ − SDF(q)) and a tube guard (lowest_i − SDF(q) below lowest_i = min(SDF(p_i),
//                 rope radius) − max_tube_penetration / 2, so the tube sinks no deeper than the
//                 original or the surface, with half the acceptance's tolerance to spare),
//                 rows ±∇SDF(q)ᵀ [I, −[q − c']×];
//      r_bbox   = √β_bbox × each recorded point's workspace violation per axis;
//      r_dmin   = √β_dmin × sign(Δ) (|Δ| − b)₊ on the originally closest point, Δ = SDF(q_d) −
//                 SDF(p_d), b = kDminBand × max_delta_min_distance: the check only asks |Δ| within
//                 its limit, so inside the band the point is free (a pull back to Δ = 0 there
//                 would cost travel, and it held hanging ropes above the workspace's top);
//      r_valid  = √(β_valid cost_valid) with the valid objective's gradient / (2 r);
//      r_held   = clearance_h − SDF(q_h) for each held rope point below its clearance
//                 min(SDF(p_h), kHandReach): the grippers must not come closer to the
//                 environment than they were (the robot was collision-free there), so the hand
//                 that holds the point does not end up inside a part;
//    δ = −G (Gᵀ JᵀJ G + μ I)⁻¹ Gᵀ Jᵀ r (corrections stay in G too: a tilt would trade a residual
//    for an unsettled rope), shortened to 2 cm in the metric S (a trust region: the hinges are
//    only piecewise linear) and halved until ½|r|² decreases (at most 5 tries), at most
//    `correction_steps` per increment, ending when no try decreases it or |δ| < 1e-6.
// 3. Feasibility after the correction (the SDF grid's version of the acceptance check): at most
//    max_occupancy_flips / 2 flips, no point more than 0.5 mm below its lowest_i, bbox and Δd−
//    within their limits, and the held points within kHeldSlack of their clearance, and the support
//    kept: of the original contacts still in contact, at most max_occupancy_flips / 2 may have an
//    up-component of the normal (n · ẑ) that changed by more than kSupportChange (a rope on a top
//    face must not end on a side face). An infeasible increment is bisected `bisections` times
//    between the last feasible X and it.
// 4. Slide along the edge instead of stopping there, up to `slides` times. At the edge X_e, the
//    residuals of the infeasible increment name the direction they constrain most: the
//    eigenvector v of the largest eigenvalue of D Gᵀ JᵀJ G D (D = diag(1, 1, 1, 1/ℓ), so yaw is
//    measured as the metres it moves points). The rest of the way, d = D⁻¹ Gᵀ difference(X_e, X_P),
//    loses that direction, d' = (I − v vᵀ) d, and the path goes on from X_e toward
//    perturbLeft(X_e, G D d') in the increments left. A rope stopped by the workspace's top keeps
//    moving sideways; one at the end of its support keeps the motion along the support. It ends
//    when |d'| < kMinSlide or no residual is active; the result is the last feasible X.
// The result is deterministic and needs no randomness beyond the target.
#pragma once

#include "augment/solver.h"

namespace augment {

inline constexpr double kBlockedShare = 0.02;
inline constexpr double kSupportChange = 0.5;
inline constexpr double kHandReach = 0.08;  // metres: about a gripper's extent from its tool point
inline constexpr double kDminBand = 0.25;   // share of max_delta_min_distance free of r_dmin
inline constexpr double kMinSlide = 0.01;   // metres (scaled): shorter re-aimed ways end the path

struct ContactSolverSettings {
  int path_steps = 8;
  int correction_steps = 6;
  int bisections = 3;
  int slides = 3;
  double damping = 1e-4;  // μ
};

// ℓ: the RMS distance of the moved points from their centroid (the metric S).
double metricLength(const MovedPoints& moved);
// The target projected onto the contact-keeping directions (step 1).
RigidTransform projectTarget(const AugmentationProblem& problem, const RigidTransform& X_target);

// Part 1 by the contact solver; records the trace (phases target and descent) when trace != null.
RigidTransform solveTransformKeepingContacts(const AugmentationProblem& problem,
                                             const RigidTransform& X_target, Trace* trace,
                                             const ContactSolverSettings& settings = {});

}  // namespace augment
