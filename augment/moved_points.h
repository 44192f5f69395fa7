// MovedPoints: the points of an example that the augmentation transform moves and the objectives
// look at, flattened into one array with a fixed layout. They are the rope of every state,
// densified to `points_per_segment` points per segment (the original used 5, so contacts between
// the recorded points count), followed by both grippers of every state. The transform's centroid c
// is the mean of all of them (original positions; fixed per example). Actions move with the same
// transform but are not moved points (they are targets, not geometry the objectives see).
//
// Layout, for S states of N rope points and P points per segment (B = (N − 1) P + 1 per state):
//   index s·B + a·P + j   rope of state s, point (1 − j/P)·rope[a] + (j/P)·rope[a+1]  (j < P);
//   index s·B + (N − 1)P  rope[N − 1] of state s; so recorded point i of state s is s·B + i·P;
//   index S·B + 2s + k    gripper k (0 left, 1 right) of state s.
// The renderer rebuilds the same array from the original example and P (collectMovedPoints), so
// trace contributions can name points by index.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "augment/example.h"
#include "augment/sdf_batch.h"
#include "augment/se3.h"

namespace augment {

struct MovedPointRef {
  enum class Kind : std::uint8_t { kRope, kGripper };
  Kind kind = Kind::kRope;
  int state = 0;
  int index = 0;          // rope: segment start a (recorded point index); gripper: 0 left, 1 right
  double fraction = 0.0;  // rope: position along segment a (0 = the recorded point)
};

struct MovedPointLayout {
  int states = 0;
  int rope_points = 0;
  int points_per_segment = 1;

  int densePerState() const { return (rope_points - 1) * points_per_segment + 1; }
  int denseCount() const { return states * densePerState(); }
  int size() const { return denseCount() + 2 * states; }
  int ropeIndex(int state, int rope_point) const {
    return state * densePerState() + rope_point * points_per_segment;
  }
  int gripperIndex(int state, int gripper) const { return denseCount() + 2 * state + gripper; }
  MovedPointRef ref(int index) const;
};

struct MovedPoints {
  MovedPointLayout layout;
  std::vector<Eigen::Vector3d> points;  // original positions, world frame, in layout order
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<int> rope;  // the recorded rope points of all states (bbox)
  // Every rope point incl. densified ones (occupancy, delta-min-distance): 0 .. denseCount − 1.
  std::vector<int> dense;
  std::vector<int> grippers;  // both grippers of all states
};

// points_per_segment ≥ 1 (1: no densification). Needs ≥ 2 rope points per state.
MovedPoints collectMovedPoints(const Example& example, int points_per_segment);

// Per-solve memo of SDF queries that lets an objective skip points whose outcome cannot have
// changed since they were last queried (see OccupancyObjective). It never changes a result; it
// belongs to one objective (owner) and is reset when another one uses it.
struct SdfQueryMemo {
  const void* owner = nullptr;
  std::vector<Eigen::Vector3d> at;  // where each point was last queried
  std::vector<double> radius2;      // squared distance from `at` within which its outcome cannot
                                    // change (OccupancyObjective); ≤ 0: query it
  std::vector<int> pending;         // this evaluation's points to query: positions in `at`
  std::vector<int> pending_points;  // their indices in TransformedPoints::points, when not the same
  SdfSamples samples;               // their SDF samples
};

// The moved points under a transform X, plus the current centroid c' = c + t that gradients refer
// to.
struct TransformedPoints {
  const MovedPoints* moved = nullptr;
  RigidTransform X;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // c' = c + t
  std::vector<Eigen::Vector3d> points;                 // q_i = X(p_i)
  mutable SdfQueryMemo memo;                           // scratch, see SdfQueryMemo

  TransformedPoints() = default;
  TransformedPoints(const MovedPoints& m, const RigidTransform& x) { set(m, x); }
  // Reuses the storage. q_i = R p_i + (c + t − R c), with Eigen's sums (the same bits as that
  // expression in Eigen), four points per step where the CPU has AVX2.
  void set(const MovedPoints& m, const RigidTransform& x);
};

// Adds a point gradient g_q of point i to the 6-D gradient in the left-perturbation frame:
// g_t += g_q, g_ω += (q_i − c') × g_q (see se3.h).
inline void addPointGradient(const TransformedPoints& q, int i, const Eigen::Vector3d& g_q,
                             Vector6d* gradient) {
  gradient->head<3>() += g_q;
  gradient->tail<3>() += (q.points[i] - q.centroid).cross(g_q);
}

// The example with rope, grippers and actions of every state moved by X about c. Joints are copied
// unchanged (part 2 of the solver re-solves them by IK).
Example transformExample(const Example& example, const RigidTransform& X, const Eigen::Vector3d& c);

}  // namespace augment
