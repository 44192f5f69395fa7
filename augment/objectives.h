// Objectives: THE one explicit list of the augmentation objectives of Problem (1) of the paper that
// are functions of the transform (the robot term L_robot is part 2 of the solver, IK, see
// solver.h). Each is a small struct in objectives/<name>.h with the fixed data in its constructor
// and one evaluate(points, cost*, gradient*, contributions*) (null: not needed); gradients are in
// the left-perturbation frame of se3.h. ObjectiveSet::forEach spells the list out once, in order;
// the solver, the trace writer and the gradient test all iterate through it.
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "augment/moved_points.h"
#include "augment/objective_ids.h"
#include "augment/objectives/bbox.h"
#include "augment/objectives/contribution.h"
#include "augment/objectives/delta_min_distance.h"
#include "augment/objectives/occupancy.h"
#include "augment/objectives/target.h"
#include "augment/objectives/valid.h"
#include "augment/scene.h"
#include "augment/sdf.h"

namespace augment {

struct ObjectiveValue {
  double cost = 0;                       // raw
  double weighted = 0;                   // weight × cost
  Vector6d gradient = Vector6d::Zero();  // raw (unweighted), left-perturbation frame
};
using ObjectiveValues = std::array<ObjectiveValue, kObjectiveCount>;

struct ObjectiveSet {
  TargetObjective target;
  BboxObjective bbox;
  ValidObjective valid;
  OccupancyObjective occupancy;
  DeltaMinDistanceObjective delta_min_distance;
  ObjectiveWeights weights = kDefaultWeights;

  // Calls f(id, objective, weight, in_descent) for every objective, in ObjectiveId order.
  // in_descent: part of the inner gradient descent (the target is approached by geodesic steps).
  template <class F>
  void forEach(F&& f) const {
    f(kTargetObjective, target, 1.0, false);
    f(kBboxObjective, bbox, weights[kBboxObjective], true);
    f(kValidObjective, valid, weights[kValidObjective], true);
    f(kOccupancyObjective, occupancy, weights[kOccupancyObjective], true);
    f(kDeltaMinDistanceObjective, delta_min_distance, weights[kDeltaMinDistanceObjective], true);
  }
};

// Builds the example-fixed objectives from the scene (θ = rope radius + contact margin) and the
// original moved points; the target is identity until the solver sets it. The validity objective
// is the scene's learned model when it has one (scene.valid.learned), else the tilt rule.
ObjectiveSet makeObjectives(const Scene& scene, const SignedDistanceField& sdf,
                            const MovedPoints& moved);

struct Evaluation {
  ObjectiveValues values;
  Vector6d descent_gradient = Vector6d::Zero();  // Σ weight × gradient over in_descent objectives
  double descent_cost = 0;                       // Σ weight × cost over in_descent objectives
  std::vector<PointContribution> contributions;  // filled only when asked
};

// Evaluates every objective at q. Contributions are collected only when with_contributions.
void evaluateObjectives(const ObjectiveSet& objectives, const TransformedPoints& q,
                        bool with_contributions, Evaluation* out);

}  // namespace augment
