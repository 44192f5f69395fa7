// Example: one recording, a time series of at least two states of the rope, the grippers and the
// robot's joints, with the actions (commanded gripper positions) between consecutive states.
// The same format is what augmentation writes back. Format in scenes/README.md ("Recordings").
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace augment {

using Points = std::vector<Eigen::Vector3d>;

struct State {
  Points rope;                              // scene.rope.points entries, world frame
  std::array<Eigen::Vector3d, 2> grippers;  // left, right tool positions
  std::vector<double> joints;               // in the order of Example::joint_names
};

struct Action {
  std::array<Eigen::Vector3d, 2> grippers;  // commanded left, right positions for the next state
};

struct Example {
  std::string name;
  std::filesystem::path scene;  // as written in the file (relative to the file's folder)
  std::vector<std::string> joint_names;
  std::vector<State> states;
  std::vector<Action> actions;  // states.size() - 1 entries
  nlohmann::json label;         // optional; null when absent; kept verbatim
};

// Reads a recording. `rope` is inline [[x,y,z],...] or a PCD path relative to the file. Throws
// core::InputError for fewer than two states, wrong point counts, non-finite numbers, bad actions.
// expected_points: the scene's rope point count (25 by default).
Example loadExample(const std::filesystem::path& path, int expected_points = 25);
Example exampleFromJson(const nlohmann::json& j, const std::filesystem::path& file,
                        int expected_points = 25);
nlohmann::json exampleToJson(const Example& example);
// Writes through a temporary file and rename.
void saveExample(const Example& example, const std::filesystem::path& path);

// Resolves Example::scene against the recording's folder.
std::filesystem::path scenePathOf(const Example& example, const std::filesystem::path& file);

}  // namespace augment

namespace augment {
// Checks that the example's joints are exactly the robot's (any order); throws core::InputError
// naming the file and the first unknown or missing joint.
void checkJointNames(const Example& example, const std::vector<std::string>& robot_joints,
                     const std::filesystem::path& file);
}  // namespace augment
