// Validity labels: the training data of the learned validity model (valid_model.h), as the paper
// made it. A label is how far a transformed motion ends from where physics would take it:
//   - a test state is a rope, its grippers and the next action, taken from a recording and first
//     settled in free space;
//   - for a transform X (about the rope centroid c of the test state, se3.h), simulate the
//     original motion (result r) and the transformed one (start X(rope), grippers X(g), action
//     X(a); result r');
//   - label = mean_j |X(r_j) − r'_j| (metres), averaged over the test states.
// Simulation is in FREE SPACE (an SDF with no geometry): the label then measures only what no
// placement can fix, the rope's response to gravity when the scene is tilted. Contacts with the
// environment are the job of L_occ and L_Δd− and must not leak into L_valid. In free space a
// translation, or a rotation about the vertical, changes nothing, so labels depend on the tilt and
// on the rope's shape.
// Transforms are drawn per axis: t uniform in ±0.25 m; ω = s·v with v uniform in ±π and one scale
// s uniform in [0, 1) per transform (small rotations, where the solver works, are covered as well
// as large ones), then made canonical as Log(Exp(ω)) (|ω| ≤ π). Everything is a pure function of
// the seed.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "augment/example.h"
#include "augment/rope_sim.h"
#include "augment/se3.h"
#include "augment/valid_model.h"

namespace augment {

// An SDF with no geometry: every query reads as far outside (≥ 100 m).
SignedDistanceField freeSpaceSdf();

struct ValidTestState {
  std::string source;  // "example-name#action"
  Points rope;         // settled in free space
  std::array<Eigen::Vector3d, 2> grippers;
  Action action;
  Points result;  // the original motion, simulated in free space
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of `rope`
};

// `count` test states spread evenly over all (recording, action) pairs in the given order, each
// settled and its original motion simulated in `free` (freeSpaceSdf()).
std::vector<ValidTestState> validTestStates(const SignedDistanceField& free,
                                            const RopeSimSettings& settings,
                                            const std::array<int, 2>& held,
                                            const std::vector<Example>& examples, int count);

std::vector<RigidTransform> sampleValidTransforms(std::uint64_t seed, int count);

// The rope error of one test state under X (see the file comment).
double validLabel(const SignedDistanceField& free, const RopeSimSettings& settings,
                  const std::array<int, 2>& held, const ValidTestState& state,
                  const RigidTransform& X);

// Spearman's rank correlation (ties get their mean rank).
double spearman(const std::vector<double>& a, const std::vector<double>& b);

struct ValidFit {
  ValidModel model;
  // Held-out (test split) figures of the final model.
  double test_rmse = 0, test_mae = 0, test_spearman = 0;
  double test_label_std = 0;
  int train = 0, validation = 0, test = 0;
};

// Splits the samples 70/15/15 in order (they are i.i.d. draws) into train, validation and test;
// picks ℓ_t, ℓ_r and λ on validation RMSE over a fixed grid; refits on train + validation with up
// to `centers` centres; reports on test. `summary` (seed, states, counts, ...) is merged into
// model.training with the figures and the label distribution.
ValidFit learnValidModel(const std::vector<Vector6d>& inputs, const std::vector<double>& labels,
                         int centers, const nlohmann::json& summary);

}  // namespace augment
