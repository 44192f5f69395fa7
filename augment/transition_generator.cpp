#include "augment/transition_generator.h"

#include <cmath>

#include "augment/recording_script.h"
#include "augment/seeds.h"
#include "augment/valid_labels.h"

namespace augment {
namespace {

// A uniform direction (a normalized standard normal) times a length uniform in [lo, hi].
Eigen::Vector3d randomOffset(Rng& rng, double lo, double hi) {
  Eigen::Vector3d d;
  do {
    d = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  } while (d.norm() < 1e-9);
  return d.normalized() * rng.uniform(lo, hi);
}

bool inside(const Aabb& box, const Eigen::Vector3d& p) {
  return (p.array() >= box.min.array()).all() && (p.array() <= box.max.array()).all();
}

// Both grippers offset; empty text when the action is one the rope and the workspace allow.
std::string drawAction(Rng& rng, const Scene& scene, const std::array<Eigen::Vector3d, 2>& from,
                       double lo, double hi, Action& action) {
  for (int k = 0; k < 2; ++k) action.grippers[k] = from[k] + randomOffset(rng, lo, hi);
  for (int k = 0; k < 2; ++k)
    if (!inside(scene.workspace, action.grippers[k])) return "gripper leaves the workspace";
  if ((action.grippers[0] - action.grippers[1]).norm() > 0.95 * scene.rope.length)
    return "grippers farther apart than the rope allows";
  return "";
}

// Collision-free IK for the grippers within `tolerance` metres, seeded from `joints` (home when
// empty) and written back into them; empty text on success.
std::string solveJoints(const TransitionContext& c, const std::array<Eigen::Vector3d, 2>& grippers,
                        double tolerance, std::vector<double>& joints) {
  if (!c.robot) return "";
  IkOptions options;
  options.restarts = 4;
  const CollisionFreeIk solved = solveIkCollisionFree(
      *c.robot, c.collision, *c.sdf, grippers, joints.empty() ? c.robot->homeJoints() : joints,
      tolerance, c.scene->robot.collision_margin, c.scene->robot.ik_attempts, options);
  if (!solved.ik.success) return "IK cannot reach the grippers";
  if (!solved.collisions.empty()) return "no collision-free IK";
  joints = solved.ik.joints;
  return "";
}

}  // namespace

double meanPointDistance(const Points& a, const Points& b) {
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]).norm();
  return a.empty() ? 0.0 : sum / double(a.size());
}

LabelledNext labelTransition(const SignedDistanceField& sdf, const RopeSimSettings& settings,
                             const State& start, const Action& action,
                             const std::array<int, 2>& held) {
  static const SignedDistanceField free = freeSpaceSdf();
  LabelledNext next;
  next.truth = simulateAction(sdf, settings, start.rope, start.grippers, action, held);
  next.predicted = simulateAction(free, settings, start.rope, start.grippers, action, held);
  next.error = meanPointDistance(next.truth, next.predicted);
  next.is_close = next.error < kCloseThreshold;
  return next;
}

std::optional<Transition> drawTransition(const TransitionContext& c,
                                         const TransitionSettings& settings, std::uint64_t seed,
                                         const std::string& name, std::string* problem) {
  const Scene& scene = *c.scene;
  const RopeSimSettings sim = ropeSimSettings(scene);
  const std::array<int, 2> held = heldIndices(scene);
  const RecordingLimits limits;
  std::string why = c.sources.empty() ? "no recorded states to start from" : "";
  for (int draw = 0; draw < settings.max_draws && !c.sources.empty(); ++draw) {
    Rng rng(splitmix64(seed ^ splitmix64(std::uint64_t(draw))));
    const int source =
        std::min(int(rng.uniform01() * double(c.sources.size())), int(c.sources.size()) - 1);
    const State& recorded = c.sources[size_t(source)];
    Action scramble, action;
    if (!(why = drawAction(rng, scene, recorded.grippers, settings.scramble_min,
                           settings.scramble_max, scramble))
             .empty())
      continue;
    State start;
    start.rope = simulateAction(*c.sdf, sim, recorded.rope, recorded.grippers, scramble, held);
    start.grippers = scramble.grippers;
    if (!(why = drawAction(rng, scene, start.grippers, settings.action_min, settings.action_max,
                           action))
             .empty())
      continue;
    Transition t;
    t.next = labelTransition(*c.sdf, sim, start, action, held);
    State next;
    next.rope = t.next.truth;
    next.grippers = action.grippers;
    const RopeStats before =
        ropeStats(*c.sdf, start.rope, sim.length / (sim.points - 1), sim.radius);
    const RopeStats after = ropeStats(*c.sdf, next.rope, sim.length / (sim.points - 1), sim.radius);
    if (std::max(before.max_strain, after.max_strain) > limits.max_strain) {
      why = "rope stretched";
      continue;
    }
    if (std::min(before.min_sdf, after.min_sdf) < limits.min_sdf) {
      why = "rope inside the environment";
      continue;
    }
    if (!(why = solveJoints(c, start.grippers, limits.ik_tolerance, start.joints)).empty())
      continue;
    next.joints = start.joints;
    if (!(why = solveJoints(c, next.grippers, limits.ik_tolerance, next.joints)).empty()) continue;
    t.example.name = name;
    if (c.robot) t.example.joint_names = c.robot->jointNames();
    t.example.states = {std::move(start), std::move(next)};
    t.example.actions = {action};
    t.example.label = {
        {"is_close", t.next.is_close}, {"error", t.next.error}, {"source", source}, {"draw", draw}};
    return t;
  }
  if (problem) *problem = why;
  return std::nullopt;
}

}  // namespace augment
