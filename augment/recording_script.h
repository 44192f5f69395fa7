// RecordingScript: how one bundled recording is made. A script names the initial rope as a
// polyline of via points and a list of gripper waypoints; simulateRecording() settles the initial
// rope with the rope simulator (the first state), then executes each waypoint as an action (the
// grippers move on straight lines to the commanded positions, then the rope settles) to get the
// next state, and solves the robot's IK for every state so that the tool links are at the
// grippers. Scripts live in assets/examples/scripts/*.json; `augscope simulate` runs them.
//
// Script format (JSON object; unknown keys are errors):
//   name         string, required: the recording's name (and its file name, NAME.json)
//   category     string, required: what the recording shows (draped, hanging, under_engine,
//                snagged, on_platform, ...); written to label.category
//   description  string, optional: one sentence; written to label.description
//   scene        string, optional: scene file relative to the script (`--scene` overrides)
//   seed         integer >= 0, optional (0): seeds the jitter
//   jitter       number >= 0, optional (0): metres; every coordinate of every via point and
//                waypoint gets a uniform offset in [-jitter, jitter] (deterministic per seed)
//   initial_settle_time  number > 0, optional (3): seconds the initial rope may take to settle
//   rope         [[x,y,z], ...], required, >= 2 via points: the initial rope's polyline
//   waypoints    [{"left": [x,y,z], "right": [x,y,z]}, ...], required, >= 1: the actions
//
// Initial rope rule (ropeFromPolyline): the rope starts at the first via point and follows the
// polyline for exactly the rope's length, measured along the polyline; a polyline longer than the
// rope is cut there, a shorter one is extended straight along its last segment. The 25 points are
// spaced equally along that path (first point at the first via point). The point held by gripper k
// (scene robot.grippers[k].rope_index) is where that gripper starts.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "augment/example.h"
#include "augment/robot.h"
#include "augment/robot_collision.h"
#include "augment/rope_sim.h"
#include "augment/scene.h"
#include "augment/sdf.h"

namespace augment {

struct RecordingScript {
  std::filesystem::path file;  // the script itself
  std::string name;
  std::string category;
  std::string description;
  std::filesystem::path scene;  // resolved against the script's folder; empty when absent
  std::uint64_t seed = 0;
  double jitter = 0;
  double initial_settle_time = 3.0;
  Points via;                     // polyline of the initial rope
  std::vector<Action> waypoints;  // commanded gripper positions, one action each
};

// Reads and validates a script; throws core::InputError naming the file and the key path.
RecordingScript loadRecordingScript(const std::filesystem::path& path);

// `points` points spaced equally along the first `length` metres of the polyline (see the rule
// above). Throws core::InputError when the polyline has fewer than 2 points or zero length.
Points ropeFromPolyline(const Points& via, int points, double length);

// The script with its jitter applied (identity when jitter is 0).
RecordingScript jittered(const RecordingScript& script);

// Numbers of one simulated state, for the report and the label.
struct RecordedStateReport {
  RopeSimSummary sim;
  std::array<double, 2> ik_error{0, 0};
  int ik_iterations = 0;
};

struct RecordingReport {
  std::vector<RecordedStateReport> states;
  double seconds = 0;
};

// Limits beyond which a simulated state rejects the script (core::InputError naming the script).
struct RecordingLimits {
  double ik_tolerance = 5e-4;  // metres between tool and gripper
  double max_strain = 0.05;    // relative segment length error
  double min_sdf = -0.005;     // metres: deepest allowed rope point
};

// Simulates the script (jitter applied) in the scene and returns the recording. `scene_ref` is
// written to Example::scene (the scene's path as seen from the recording's folder). The label holds
// category, description, script name, seed, jitter, the simulator settings and per-state numbers.
// Throws core::InputError naming the script when IK fails for a state or a state breaks the limits.
// With a RobotCollision, IK is collision-free (solveIkCollisionFree with the scene's
// robot.collision_margin and robot.ik_attempts), and a state whose robot cannot reach the grippers
// without a link too close to the environment is an core::InputError naming the state and the link.
Example simulateRecording(const RecordingScript& script, const Scene& scene,
                          const SignedDistanceField& sdf, const RobotModel& robot,
                          const RopeSimSettings& settings, const std::string& scene_ref,
                          const RecordingLimits& limits = {}, RecordingReport* report = nullptr,
                          const RobotCollision* collision = nullptr);

}  // namespace augment
