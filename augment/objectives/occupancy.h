// OccupancyObjective (the paper's L_occ): every rope point keeps its occupancy. Occupancy is of the
// rope's volume: O(p) = [SDF(p) < θ], θ = rope radius + contact margin, so a rope resting on a
// surface counts as touching it. Over the densified rope points q_i = X(p_i) of every state:
//   lost contact  (O(p)=1, O(q)=0): cost SDF(q) − θ,  g_q = +∇SDF(q)  (kind kAttract: descent pulls
//                                    the point back toward the surface)
//   new contact   (O(p)=0, O(q)=1): cost θ − SDF(q),  g_q = −∇SDF(q)  (kind kRepel: pushed out)
// This is the paper's SDF(q)(O(p) − O(q)) shifted by θ so that it is non-negative, and its gradient
// is exactly the paper's directly defined ∇SDF(q)(O(p) − O(q)).
// Penetration guard (O cannot tell touching from sinking in): a point with SDF(q) < −tol whose
// original had SDF(p) ≥ −tol adds cost (−tol − SDF(q)) and g_q = −∇SDF(q) (kind kPenetration), and
// counts as a violation in the final check.
// Point gradients go into the 6-D gradient in the left-perturbation frame (se3.h); contributions
// carry −g_q. Units: metres. The cost is piecewise smooth: exact where no point changes class.
// Speed (the solver's hot path): a point that contributed nothing when last queried at q_k with
// value s_k is skipped while |q − q_k| < r_k, the radius within which the SDF changes by less
// than its margin min(|s_k − θ|, s_k + tol) (lipschitzRadius: the margin over a Lipschitz bound of
// the interpolated SDF around q_k, sdf.h), because then neither its class nor its guard can have
// changed. Memo in TransformedPoints::memo; results are identical without it. The points left
// are sampled four at a time (sampleSdf, sdf_batch.h: the same bits as one at a time), then their
// costs and gradients are summed in point order.
#pragma once

#include <memory>
#include <vector>

#include "augment/moved_points.h"
#include "augment/objectives/contribution.h"
#include "augment/objectives/objective_inputs.h"
#include "augment/sdf.h"

namespace augment {

struct OccupancyCounts {
  int lost = 0;          // occupied originally, free now
  int gained = 0;        // free originally, occupied now
  int penetrations = 0;  // newly deeper than the tolerance
  int flips() const { return lost + gained; }
};

struct OccupancyObjective {
  const SignedDistanceField* sdf = nullptr;
  double threshold = 0.015;  // θ
  double tolerance = 0.003;
  std::vector<double> original_sdf;  // SDF(p_i) per moved point of MovedPoints::dense
  double lipschitz = 2.0;            // interpolantLipschitzBound(*sdf)
  // sdf->lipschitz, or computed here for a field that has none (e.g. built by hand).
  std::shared_ptr<const SdfLipschitz> bounds;

  OccupancyObjective() = default;
  OccupancyObjective(const SignedDistanceField& field, const MovedPoints& moved, double theta,
                     double penetration_tolerance);
  // θ = rope radius + contact margin.
  static OccupancyObjective make(const ObjectiveInputs& in);
  void evaluate(const TransformedPoints& q, double* cost, Vector6d* gradient,
                std::vector<PointContribution>* contributions) const;
  OccupancyCounts count(const TransformedPoints& q) const;
};

// A bound L with |SDF(a) − SDF(b)| ≤ L |a − b| for the interpolated field including its extension
// outside the grid (sdf.h): the largest cellGradientBoundSquared over the cells, plus 1 for the
// unit vector of the outside term, under a square root (≈ 1.4 to 2 for an exact distance field).
double interpolantLipschitzBound(const SignedDistanceField& sdf);

}  // namespace augment
