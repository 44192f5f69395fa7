// The classifier's input for a transition (state, action) in a scene, as in the paper: the rope
// relative to its centroid, the action, and the environment around the rope.
//   [ rope_i − c (25 × 3) | grippers_k − c (2 × 3) | action_k − gripper_k (2 × 3)
//     | SDF(rope_i) (25) | ∇SDF(rope_i) (25 × 3) ]
// c the rope's centroid; world axes, metres. The environment enters through the SDF at the rope's
// points, so a rope moved relative to the engine bay is a different input (which is what an
// augmentation changes); the rope's shape and the action enter relative to the rope.
#pragma once

#include <Eigen/Core>

#include "augment/example.h"
#include "augment/sdf.h"

namespace pipeline {

int transitionFeatureCount(int rope_points);

// Features of states[0] and actions[0] of a two-state example.
Eigen::VectorXf transitionFeatures(const augment::Example& example,
                                   const augment::SignedDistanceField& sdf);

}  // namespace pipeline
