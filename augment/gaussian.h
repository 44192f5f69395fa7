// Gaussian baseline: the paper's comparison method. Independent Gaussian noise is added to every
// dimension of the example: each rope point and gripper coordinate of every state and each action
// coordinate (σ = scene.solver.gaussian_sigma_position, metres) and each joint
// (gaussian_sigma_joint, radians),
// with draws from Rng(seed) in that order (states: rope, grippers, joints; then actions). The
// environment is stationary and stays. The same acceptance check as for optimized augmentations is
// run (IK error = distance between the noisy joints' tool links and the noisy held rope points),
// and the status follows it, so the two methods can be compared. No transform: target and final are
// identity, and the trace holds a single kCheck step.
#pragma once

#include <cstdint>

#include "augment/solver.h"

namespace augment {

AugmentationResult gaussianAugmentation(const AugmentationProblem& problem, std::uint64_t seed,
                                        bool trace, bool contributions = true);

}  // namespace augment
