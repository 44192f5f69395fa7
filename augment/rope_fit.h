// Rope fit: the ordered rope state of one frame, fitted to the rope's points of a depth camera's
// cloud (cloud_filter.h gives those points). The rope is a tube of radius r about a curve through
// P points x_0..x_{P-1}, x_0 at the left gripper and x_{P-1} at the right one (the grippers hold
// the rope's ends), consecutive points one segment length h = rope length / (P - 1) apart.
//
// The curve is a chain of M = k (P - 1) + 1 nodes (k = nodes_per_segment). The fit has four steps:
// 1. Ordering. The points are voxelized into skeleton nodes, each moved twice to the mean of the
//    cloud points within contraction_radius (which pulls a tube's surface points onto its axis)
//    and merged on a grid of node_spacing. The order is the shortest path from the left gripper
//    through every node to the right gripper (farthest insertion, then 2-opt and or-opt moves):
//    along the rope nodes are closer than across a bend, a hairpin's neck or a gap, and a path
//    that skipped a loop would have to come back for it.
// 2. Refinement, up to `iterations` times (until no node moves stop_step): each cloud point q is
// projected onto its nearest chain
//    segment (a, a+1) at parameter t, and the chain minimizes
//      Σ_q |(1 - t) x_a + t x_{a+1} - q|²  +  w_b Σ_j |x_{j-1} - 2 x_j + x_{j+1}|²
//        +  w_l Σ_j |x_{j+1} - x_j - (L / (M - 1)) τ_j|²
//    with x_0 and x_{M-1} fixed at the grippers, τ_j the current unit direction of segment j (the
//    inextensibility of the rope, linearized), w_b = smoothness · n / M and w_l = length_weight ·
//    n / M for n points used, and points farther than r + trim from the chain left out. The
//    normal equations are solved for all three coordinates with one M×M Cholesky. Interior nodes
//    nearer the environment than r (the scene's signed distance, when given) are then moved out
//    along its gradient g to r: x += (r - sdf(x)) g / |g| (the rope rests on surfaces, it does not
//    pass through them). Then the chain is resampled to equal arc-length spacing. Across an
//    occlusion gap the nodes have no points; the bending and length terms bridge it with a curve
//    of the rope's length, which would cut through a part where the gap wraps over its edge.
// 3. Placement. The points are walked along the chain from the left gripper, each the first
//    place on the chain one segment length h (a straight line) from the one before, and likewise
//    from the right gripper; point i blends the two walks, weighted by (1 - i/(P-1))
//    exp(-g_left / walk_gap_scale) and (i/(P-1)) exp(-g_right / walk_gap_scale), g the occluded
//    chain length a walk crossed to reach it: a walk is trusted until it crosses a gap, whose
//    true length is unknown.
// 4. Occluded points settle (with the environment given). The points whose arc length (the
//    blend of their two walks' arc lengths) lies inside an occluded span are let go under the
//    rope simulation (rope_sim.h, the default settings for this rope: gravity, stretch and
//    bending constraints, contacts with friction), every other point held where step 3 placed it,
//    until at rest (tested from min_settle_time on, at most max_settle_time), then its length
//    pass. Where the camera saw nothing, the rope is where it would come to rest from the bridge:
//    sagging under its weight, lying on the surfaces below, of its own length between the seen
//    points, not the smoothest curve.
// Temporal prior: given the previous state's fit, its points moved with the grippers (point i by
// (1 - i/(P-1)) Δleft + i/(P-1) Δright) start a second refinement; the result with the lower score
//   mean(min(|d - r|, trim)) + walk_disagreement_weight · max_i |s_left(i) - s_right(i)|
// is kept, the prior on ties, s_left(i) and s_right(i) the arc lengths at which the two walks of
// step 3 put point i. On a chain with the rope's length where the rope has it the walks agree; a
// chain that explains the cloud as well but lacks a loop's length, or takes a loop's nodes in
// another order (a straight step then skips other arc from either side), puts them apart.
// Both keep point i at the same length of rope from the left gripper, the same material point of
// an inextensible rope.
//
// Diagnostics: residual = |d - r|, d the distance of a cloud point from the chain (its distance
// to the fitted tube's surface); coverage = the share of chain samples (every coverage_step) that
// have a cloud point within r + coverage_distance; occluded spans = the arc-length intervals of
// the uncovered samples; stretch = the chain's length / the rope's length. Deterministic: no
// random draws, a fixed order everywhere.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "augment/example.h"
#include "augment/sdf.h"

namespace augment {

struct RopeFitOptions {
  int nodes_per_segment = 1;
  double skeleton_voxel = 0.02;
  double contraction_radius = 0.02;
  double node_spacing = 0.012;  // contracted nodes are merged on a grid of this size
  int iterations = 30;
  double stop_step = 1e-4;  // refinement stops once no node moves farther than this (metres)
  double smoothness = 0.003;
  double length_weight = 2.0;
  double walk_gap_scale = 0.01;            // metres of occluded chain that cut a walk's weight by e
  double walk_disagreement_weight = 0.01;  // residual metres per metre the walks disagree
  double trim = 0.03;
  double coverage_distance = 0.01;
  double coverage_step = 0.005;
  double max_gripper_distance = 0.1;  // the cloud must come this close to at least one gripper
  bool settle_occluded = true;        // step 4 (it also needs RopeFitInput::environment)
};

struct RopeFitInput {
  const Points* cloud = nullptr;  // the rope's points, world frame (filterRopeCloud)
  std::array<Eigen::Vector3d, 2> grippers;
  int points = 25;
  double length = 0.8;
  double radius = 0.01;
  const Points* prior = nullptr;  // the previous state's fit (points entries), or null
  // The scene's field for steps 2 and 4, or null (then neither pushes out nor settles).
  const SignedDistanceField* environment = nullptr;
};

struct OccludedSpan {
  double begin = 0, end = 0;  // arc length from point 0, metres
};

struct RopeFitDiagnostics {
  static constexpr double kNotRun = std::numeric_limits<double>::quiet_NaN();
  double residual_mean = kNotRun, residual_max = kNotRun;
  double coverage = kNotRun;
  double stretch = kNotRun;
  double curve_length = kNotRun;
  int cloud_points = 0;                // points the fit saw
  bool from_prior = false;             // the prior's refinement won
  double walk_disagreement = kNotRun;  // max_i |s_left(i) - s_right(i)|, metres (see the header)
  std::vector<OccludedSpan> occluded;
};

struct RopeFit {
  Points rope;  // `points` entries; empty when error is set
  RopeFitDiagnostics diagnostics;
  std::string error;  // empty: fitted; else why not (one phrase)
};

RopeFit fitRope(const RopeFitInput& input, const RopeFitOptions& options = {});

}  // namespace augment
