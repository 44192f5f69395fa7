#include "augment/recording_script.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "augment/json_reader.h"
#include "augment/text_format.h"
#include "core/input_error.h"

namespace augment {
namespace {

nlohmann::json settingsJson(const RopeSimSettings& s) {
  return {{"points", s.points},
          {"length", s.length},
          {"radius", s.radius},
          {"mass", s.mass},
          {"dt", s.dt},
          {"iterations", s.iterations},
          {"damping", s.damping},
          {"bending_compliance", s.bending_compliance},
          {"friction", s.friction},
          {"gripper_speed", s.gripper_speed},
          {"min_settle_time", s.min_settle_time},
          {"max_settle_time", s.max_settle_time},
          {"rest_speed", s.rest_speed}};
}

}  // namespace

RecordingScript loadRecordingScript(const std::filesystem::path& path) {
  const nlohmann::json doc = readJsonFile(path);
  const JsonReader root(doc, path);
  root.allowOnly({"name", "category", "description", "scene", "seed", "jitter",
                  "initial_settle_time", "rope", "waypoints"});
  RecordingScript script;
  script.file = path;
  script.name = root.at("name").string();
  if (script.name.empty()) root.at("name").fail("is empty");
  for (char c : script.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) {
      root.at("name").fail("\"" + script.name +
                           "\" has characters other than letters, digits, '_' and '-'");
    }
  }
  script.category = root.at("category").string();
  if (script.category.empty()) root.at("category").fail("is empty");
  root.read("description", script.description);
  if (root.has("scene")) {
    const std::filesystem::path rel(root.at("scene").string());
    script.scene = rel.is_absolute() ? rel : path.parent_path() / rel;
  }
  if (root.has("seed")) {
    const int seed = root.at("seed").integer();
    if (seed < 0) root.at("seed").fail("is " + std::to_string(seed) + ", expected >= 0");
    script.seed = static_cast<std::uint64_t>(seed);
  }
  root.read("jitter", script.jitter);
  if (script.jitter < 0) root.at("jitter").fail("is negative, expected metres >= 0");
  if (root.has("initial_settle_time")) {
    script.initial_settle_time = root.at("initial_settle_time").positive();
  }

  const JsonReader rope = root.at("rope");
  if (rope.size() < 2) {
    rope.fail("has " + std::to_string(rope.size()) + " via points, expected at least 2");
  }
  for (size_t i = 0; i < rope.size(); ++i) script.via.push_back(rope[i].vec3());
  for (size_t i = 0; i + 1 < script.via.size(); ++i) {
    if ((script.via[i + 1] - script.via[i]).norm() < 1e-9) {
      rope[i + 1].fail("repeats the previous via point");
    }
  }

  const JsonReader waypoints = root.at("waypoints");
  if (waypoints.size() < 1) waypoints.fail("is empty, expected at least 1 waypoint");
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const JsonReader w = waypoints[i];
    w.allowOnly({"left", "right"});
    Action action;
    action.grippers = {w.at("left").vec3(), w.at("right").vec3()};
    script.waypoints.push_back(action);
  }
  return script;
}

Points ropeFromPolyline(const Points& via, int points, double length) {
  if (via.size() < 2) {
    throw core::InputError("rope polyline has " + std::to_string(via.size()) +
                           " via points, expected at least 2");
  }
  AUGSCOPE_CHECK(points >= 2 && length > 0, "points %d, length %g", points, length);
  std::vector<double> arc(via.size(), 0.0);
  for (size_t i = 1; i < via.size(); ++i) arc[i] = arc[i - 1] + (via[i] - via[i - 1]).norm();
  if (arc.back() <= 0) throw core::InputError("rope polyline has zero length");

  Points rope(points);
  size_t segment = 0;  // via[segment] .. via[segment + 1] holds the arc length s
  for (int k = 0; k < points; ++k) {
    const double s = length * k / (points - 1);
    while (segment + 2 < via.size() && arc[segment + 1] < s) ++segment;
    const Eigen::Vector3d& a = via[segment];
    const Eigen::Vector3d& b = via[segment + 1];
    const double seg_length = arc[segment + 1] - arc[segment];
    if (seg_length <= 0) {
      rope[k] = a;
      continue;
    }
    // Beyond the last via point this extrapolates along the last segment.
    rope[k] = a + ((s - arc[segment]) / seg_length) * (b - a);
  }
  return rope;
}

RecordingScript jittered(const RecordingScript& script) {
  RecordingScript out = script;
  if (script.jitter <= 0) return out;
  // mt19937_64's output sequence is fixed by the standard; the mapping to [-1, 1) is ours, so the
  // jitter is identical on every platform.
  std::mt19937_64 rng(script.seed);
  auto offset = [&]() {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
    return script.jitter * (2 * u - 1);
  };
  auto shake = [&](Eigen::Vector3d& p) {
    for (int a = 0; a < 3; ++a) p[a] += offset();
  };
  for (Eigen::Vector3d& p : out.via) shake(p);
  for (Action& action : out.waypoints) {
    shake(action.grippers[0]);
    shake(action.grippers[1]);
  }
  return out;
}

Example simulateRecording(const RecordingScript& original, const Scene& scene,
                          const SignedDistanceField& sdf, const RobotModel& robot,
                          const RopeSimSettings& settings, const std::string& scene_ref,
                          const RecordingLimits& limits, RecordingReport* report,
                          const RobotCollision* collision) {
  const auto start = std::chrono::steady_clock::now();
  const RecordingScript script = jittered(original);
  const std::array<int, 2> held = heldIndices(scene);

  Example example;
  example.name = script.name;
  example.scene = scene_ref;
  example.joint_names = robot.jointNames();

  RecordingReport local_report;
  // IK seeds: the robot's home posture for the first state, then the previous state's solution.
  std::vector<double> seed = robot.homeJoints();
  IkOptions ik_options;
  ik_options.restarts = 4;

  auto addState = [&](const Points& rope, const RopeSimSummary& sim) {
    const size_t index = example.states.size();
    const std::string where = "state " + std::to_string(index);
    if (sim.stats.max_strain > limits.max_strain) {
      throw core::InputError(
          script.file,
          where + ": rope stretched by " +
              format("%.1f%% (limit %.1f%%)", 100 * sim.stats.max_strain, 100 * limits.max_strain) +
              "; are the grippers farther apart than the rope allows?");
    }
    if (sim.stats.min_sdf < limits.min_sdf) {
      throw core::InputError(script.file,
                             where + ": rope point " + std::to_string(sim.stats.min_sdf_index) +
                                 format(" is %.1f mm inside the environment (limit %.1f mm)",
                                        -1e3 * sim.stats.min_sdf, -1e3 * limits.min_sdf));
    }
    State state;
    state.rope = rope;
    state.grippers = {rope[held[0]], rope[held[1]]};
    const CollisionFreeIk solved =
        solveIkCollisionFree(robot, collision, sdf, state.grippers, seed, limits.ik_tolerance,
                             scene.robot.collision_margin, scene.robot.ik_attempts, ik_options);
    const IkResult& ik = solved.ik;
    if (ik.success && !solved.collisions.empty()) {
      throw core::InputError(script.file,
                             where + ": no collision-free IK in " + std::to_string(solved.starts) +
                                 " starts: robot " +
                                 solved.collisions.front().describe(collision->environment(),
                                                                    scene.robot.collision_margin));
    }
    if (!ik.success) {
      const Eigen::Vector3d& l = state.grippers[0];
      const Eigen::Vector3d& r = state.grippers[1];
      throw core::InputError(
          script.file, where + ": IK failed for grippers left " +
                           format("(%.3f, %.3f, %.3f)", l.x(), l.y(), l.z()) + " right " +
                           format("(%.3f, %.3f, %.3f)", r.x(), r.y(), r.z()) +
                           format(": tool errors %.4f, %.4f m > tolerance %.4f m", ik.error[0],
                                  ik.error[1], limits.ik_tolerance));
    }
    seed = ik.joints;
    state.joints = ik.joints;
    example.states.push_back(std::move(state));
    RecordedStateReport r;
    r.sim = sim;
    r.ik_error = ik.error;
    r.ik_iterations = ik.iterations;
    local_report.states.push_back(r);
  };

  const Points initial = ropeFromPolyline(script.via, settings.points, settings.length);
  RopeSimSummary summary;
  Points rope = settleRope(sdf, settings, initial, held, script.initial_settle_time, &summary);
  addState(rope, summary);
  for (const Action& action : script.waypoints) {
    const std::array<Eigen::Vector3d, 2> grippers = example.states.back().grippers;
    rope = simulateAction(sdf, settings, rope, grippers, action, held, &summary);
    example.actions.push_back(action);
    addState(rope, summary);
  }

  nlohmann::json states = nlohmann::json::array();
  for (const RecordedStateReport& r : local_report.states) {
    states.push_back({{"min_sdf", r.sim.stats.min_sdf},
                      {"contacts", r.sim.stats.contacts},
                      {"max_strain", r.sim.stats.max_strain},
                      {"settled", r.sim.settled},
                      {"ik_error", {r.ik_error[0], r.ik_error[1]}}});
  }
  example.label = {{"category", script.category},
                   {"description", script.description},
                   {"script", script.file.filename().string()},
                   {"seed", script.seed},
                   {"jitter", script.jitter},
                   {"simulator", settingsJson(settings)},
                   {"states", states}};
  local_report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report != nullptr) *report = std::move(local_report);
  return example;
}

}  // namespace augment
