// Trace: the record of one augmentation's solve, step by step, complete enough to redraw any step
// without re-running: each step holds the transform it produced (the renderer re-applies it to the
// original moved points, rebuilt by collectMovedPoints from the source example and
// points_per_segment, see moved_points.h), every objective's raw and weighted cost and raw 6-D
// gradient evaluated there, the sparse per-point contributions and the step size. Only the
// transform, phase, indices and step size are stored (trace_file.h); the rest is a deterministic
// function of them and is recomputed on reading (trace_replay.h). The update that led to a step is
// difference(previous X, X) (se3.h).
//
// Phases, in order: for each outer iteration k, one kTarget step (X moved along the geodesic toward
// X_target), then kDescent steps (one projected gradient step each); then one kIk step (part 2;
// contributions of kind kRobot per state and gripper) and one kCheck step (the final acceptance
// check's evaluation). The Gaussian baseline records only kCheck.
#pragma once

#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "augment/objectives.h"
#include "augment/se3.h"

namespace augment {

enum class TracePhase : std::uint8_t { kTarget, kDescent, kIk, kCheck };
std::string_view tracePhaseName(TracePhase phase);
std::optional<TracePhase> tracePhaseFromName(std::string_view name);

struct TraceStep {
  int iteration = 0;  // 0, 1, 2, … over the whole augmentation
  int outer = 0;      // outer iteration k (ik/check: the last one run)
  int inner = 0;      // descent: inner iteration i within outer k; otherwise 0
  TracePhase phase = TracePhase::kTarget;
  RigidTransform X;                                              // the transform after this step
  ObjectiveValues objectives;                                    // evaluated at X
  double robot_cost = std::numeric_limits<double>::quiet_NaN();  // kIk/kCheck: L_robot (metres)
  std::vector<PointContribution> contributions;                  // at X
  // Paper solver: descent: α; target: the fraction of the remaining way (1/(K − k)). Contact
  // solver: target: 1/path_steps; descent: 1 (a correction), 0 (the closing step to the result).
  double step_size = 0;
};

struct Trace {
  std::vector<TraceStep> steps;
  // Record each step's per-point contributions in memory. Off, steps keep their costs and
  // gradients but no contributions, which no file holds anyway (replay recomputes them).
  bool contributions = true;
};

// A step at X from the evaluation there (its values and contributions are copied).
TraceStep traceStep(int iteration, int outer, int inner, TracePhase phase, const RigidTransform& X,
                    const Evaluation& eval, double step_size);

}  // namespace augment
