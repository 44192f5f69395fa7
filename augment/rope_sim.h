// RopeSimulator: position-based dynamics (XPBD with small steps) of a rope of N points (default 25
// over 0.8 m, radius 1 cm, 0.2 kg) with gravity along -z, stretch constraints between neighbours
// (rest length L/(N-1)), soft bending constraints between points i and i+2, collision with the
// environment through its SDF (a point with SDF < radius is pushed out along the SDF gradient and
// friction damps its tangential motion) and the two held points pinned to the grippers (pin()
// holds further points where they are, to settle only part of a rope). It produces the bundled
// recordings and re-simulates augmented examples to test their validity.
//
// Conventions:
// - Fixed time step and iteration counts, one thread, no randomness: a run is a pure function of
//   its inputs (bit-identical on the same build).
// - An action moves both grippers on straight lines from their current to the commanded positions;
//   the gripper with the longer way moves at gripper_speed and both arrive together. Then the rope
//   settles: it steps until every point is slower than rest_speed (checked after min_settle_time)
//   or max_settle_time has passed.
// - After settling, a length pass projects the stretch constraints (pins held, collisions kept)
//   until every segment it can move (one end not held) is within length_tolerance of its rest
//   length or length_iterations ran.
// - Rope self-collision is not modelled.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "augment/example.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "augment/sdf_batch.h"

namespace augment {

struct RopeSimSettings {
  int points = 25;
  double length = 0.8;  // metres
  double radius = 0.01;
  double mass = 0.2;  // kg, spread evenly over the points
  Eigen::Vector3d gravity{0, 0, -9.81};
  double dt = 1.0 / 500.0;               // seconds per step
  int iterations = 2;                    // constraint iterations per step
  bool collide_every_iteration = false;  // else collisions are solved after the last iteration
  double damping = 4.0;                  // 1/s: velocities decay as exp(-damping * t)
  double bending_compliance = 1e-2;      // XPBD compliance (m/N) of the i..i+2 distance constraints
  double friction = 0.6;                 // Coulomb coefficient for contacts with the environment
  double gripper_speed = 0.25;           // m/s along an action
  double min_settle_time = 0.3;          // s of settling before the rest test starts
  double max_settle_time = 1.5;          // s of settling at most
  double rest_speed = 0.01;              // m/s: the rope is at rest when every point is slower
  double length_tolerance = 0.01;  // relative: the length pass stops when all segments are within
  int length_iterations = 200;     // iterations of the length pass at most
};

// Settings for the scene's rope (points, length, radius); everything else default.
RopeSimSettings ropeSimSettings(const Scene& scene);
// The rope point each gripper holds: {robot.grippers[0].rope_index, robot.grippers[1].rope_index}.
std::array<int, 2> heldIndices(const Scene& scene);

// Numbers that describe a rope configuration against the environment.
struct RopeStats {
  double max_strain = 0;  // max over segments of |length / rest length - 1|
  double min_sdf = 0;     // min over points of SDF(p) (metres; the rope surface is at radius)
  int min_sdf_index = -1;
  int contacts = 0;  // points with SDF(p) < radius + contact_margin
};
RopeStats ropeStats(const SignedDistanceField& sdf, const Points& rope, double rest_length,
                    double radius, double contact_margin = 0.005);

// The outcome of simulateAction; by default it says it was not run.
struct RopeSimSummary {
  bool ran = false;
  int steps = 0;         // simulation steps in total (motion + settling)
  int motion_steps = 0;  // of which the grippers moved
  bool settled = false;  // came to rest before max_settle_time
  int length_iterations = 0;
  RopeStats stats;  // of the final rope
  std::string message() const;
};

class RopeSimulator {
 public:
  // The SDF must outlive the simulator. held = indices of the points the grippers hold (left,
  // right); they must differ.
  RopeSimulator(const SignedDistanceField& sdf, const RopeSimSettings& settings,
                const std::array<int, 2>& held);

  // Holds point i where it is (reset() keeps it held); for settling only part of a rope.
  void pin(int i);
  // Starts from the given points (settings.points of them) at rest; the grippers are placed at
  // the held points.
  void reset(const Points& rope);
  // One time step with the grippers moving linearly to `grippers` during the step.
  void step(const std::array<Eigen::Vector3d, 2>& grippers);
  // Moves the grippers to the targets (straight lines, see the header comment); returns the steps.
  int moveGrippers(const std::array<Eigen::Vector3d, 2>& targets);
  // Steps with the grippers still until at rest (or max_time); returns whether it came to rest.
  bool settle(double min_time, double max_time);
  // Projects stretch constraints (and collisions) until every segment with a point not held is
  // within length_tolerance; returns the iterations used. Velocities are zeroed.
  int projectLengths();

  const Points& points() const { return x_; }
  const std::array<Eigen::Vector3d, 2>& grippers() const { return grippers_; }
  int steps() const { return steps_; }
  double restLength() const { return rest_; }
  double maxSpeed() const;
  double kineticEnergy() const;    // J
  double potentialEnergy() const;  // J, gravitational, relative to z = 0
  double maxStrain() const;

 private:
  // maxStrain, over only the segments the stretch constraints can correct (one end not held) when
  // movable_only: the length pass's stopping test, which a segment between two held points could
  // never pass.
  double maxStrainOver(bool movable_only) const;
  void solveStretch(int i);
  void solveBend(int i, double compliance_dt2);
  // Pushes points with SDF < radius out along the gradient; optionally records the push-out for
  // the step's friction.
  void solveCollisions(bool record_contacts);

  const SignedDistanceField& sdf_;
  SdfSampler sampler_;  // sdf_'s constants, for the collision pass
  RopeSimSettings settings_;
  std::array<int, 2> held_;
  double rest_ = 0;
  double inv_mass_ = 0;
  Points x_, x_prev_, v_;
  std::vector<double> w_;              // inverse masses (0 for held points)
  std::vector<int> free_;              // the points with w_ > 0, in order
  SdfSamples samples_;                 // the collision pass's SDF samples of free_
  std::vector<double> lambda_bend_;    // XPBD multipliers of the bending constraints
  std::vector<double> contact_depth_;  // total push-out of each point in this step
  Points contact_normal_;
  std::array<Eigen::Vector3d, 2> grippers_;
  int steps_ = 0;
};

// Simulates moving the grippers from `grippers` to `action`, then lets the rope settle and
// projects lengths; returns the rope's points afterwards. rope[held_indices[k]] is held by
// gripper k (0 left, 1 right) and is moved to grippers[k] first.
Points simulateAction(const SignedDistanceField& sdf, const RopeSimSettings& settings,
                      const Points& rope, const std::array<Eigen::Vector3d, 2>& grippers,
                      const Action& action, const std::array<int, 2>& held_indices,
                      RopeSimSummary* summary = nullptr);

// Lets a rope settle from the given points with the grippers at its held points (used for the
// first state of a recording), then projects lengths.
Points settleRope(const SignedDistanceField& sdf, const RopeSimSettings& settings,
                  const Points& rope, const std::array<int, 2>& held_indices, double max_time,
                  RopeSimSummary* summary = nullptr);

}  // namespace augment
