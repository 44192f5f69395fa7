// Transitions for the learning-benefit experiment (pipeline/benefit.h): random start states and
// gripper actions around a scene's recordings, each simulated by the true dynamics and by an
// approximate model, and labelled as the paper's classifier examples are.
//
// - True dynamics: the rope simulator (rope_sim.h) in the scene's SDF.
// - Approximate model: the same simulator in free space (valid_labels.h freeSpaceSdf). It is right
// wherever
//   the rope touches nothing and wrong where contacts matter, as the paper's learned model was.
// - Label: is_close = the mean point distance between the approximate and the true next rope is
//   below kCloseThreshold (the original's 0.05 m, the same mean error as the re-simulation check).
// - A draw: a recorded state (uniformly over every state of every recording), then a scramble
//   (both grippers move by a random offset, simulated by the true dynamics) gives the start state;
//   then a random action (offsets again) is the transition. Offsets: a uniform direction and a
//   length uniform in [min, max]. Grippers stay in the workspace and within 95% of the rope's
//   length of each other; both states need collision-free IK (as recordings do). A draw that fails
//   any of that is drawn again from the next sub-seed, max_draws draws at most.
// Every draw is a pure function of (sources, settings, seed).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "augment/example.h"
#include "augment/robot.h"
#include "augment/robot_collision.h"
#include "augment/rope_sim.h"
#include "augment/scene.h"
#include "augment/sdf.h"

namespace augment {

inline constexpr double kCloseThreshold = 0.05;  // metres, mean point distance

struct TransitionSettings {
  double scramble_min = 0.03, scramble_max = 0.20;  // metres per gripper
  double action_min = 0.05, action_max = 0.25;      // metres per gripper
  int max_draws = 20;
};

struct TransitionContext {
  const Scene* scene = nullptr;
  const SignedDistanceField* sdf = nullptr;
  const RobotModel* robot = nullptr;
  const RobotCollision* collision = nullptr;  // null: IK without the collision check
  std::vector<State> sources;                 // recorded states to start from (joints unused)
};

double meanPointDistance(const Points& a, const Points& b);

// The next rope of both models from `start` under `action`, and the label.
struct LabelledNext {
  Points truth, predicted;
  double error = 0;  // mean point distance, metres
  bool is_close = false;
};
LabelledNext labelTransition(const SignedDistanceField& sdf, const RopeSimSettings& settings,
                             const State& start, const Action& action,
                             const std::array<int, 2>& held);

// A labelled transition as a two-state example (joints in RobotModel::jointNames() order, named
// `name`); label JSON {"is_close", "error", "source" (index into sources), "draw" (sub-draw)}.
struct Transition {
  Example example;
  LabelledNext next;
};

// Empty when no sub-draw passed; `problem` then receives the last sub-draw's problem.
std::optional<Transition> drawTransition(const TransitionContext& context,
                                         const TransitionSettings& settings, std::uint64_t seed,
                                         const std::string& name, std::string* problem = nullptr);

}  // namespace augment
