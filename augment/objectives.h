// Objectives: the augmentation objectives of Problem (1) of the paper that are functions of the
// transform (the robot term L_robot is part 2 of the solver, IK, see solver.h), as listed once in
// objective_list.h. Each is a small struct in objectives/<name>.h with the fixed data in its
// constructor, a static make(ObjectiveInputs) and one evaluate(points, cost*, gradient*,
// contributions*) (null: not needed); gradients are in the left-perturbation frame of se3.h.
// ObjectiveSet::forEach goes through the list in order; the solver, the trace writer and the
// gradient test all iterate through it.
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "augment/moved_points.h"
#include "augment/objective_headers.h"  // generated: every header of augment/objectives/
#include "augment/objective_ids.h"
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
#define AUGMENT_OBJECTIVE_MEMBER(Name, member, label, weight, in_descent, point_arrows) \
  Name##Objective member;
  AUGMENT_OBJECTIVES(AUGMENT_OBJECTIVE_MEMBER)
#undef AUGMENT_OBJECTIVE_MEMBER
  ObjectiveWeights weights = kDefaultWeights;

  // Calls f(id, objective, weight, in_descent) for every objective, in ObjectiveId order.
  template <class F>
  void forEach(F&& f) const {
#define AUGMENT_OBJECTIVE_CALL(Name, member, label, weight, in_descent, point_arrows) \
  f(k##Name##Objective, member, weights[k##Name##Objective], in_descent);
    AUGMENT_OBJECTIVES(AUGMENT_OBJECTIVE_CALL)
#undef AUGMENT_OBJECTIVE_CALL
  }
};

// Builds the example-fixed objectives (each one's make) from the scene and the original moved
// points; the target is identity until the solver sets it.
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
