#include "augment/example.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "augment/json_reader.h"
#include "augment/pcd_reader.h"
#include "core/input_error.h"

namespace augment {
namespace {

constexpr const char* kFormat = "augscope.recording";
constexpr int kVersion = 1;

Points readRope(const JsonReader& rope, int expected_points) {
  if (rope.raw().is_string()) {
    const std::filesystem::path rel(rope.string());
    const std::filesystem::path pcd = rel.is_absolute() ? rel : rope.file().parent_path() / rel;
    try {
      return readPcdPoints(pcd, expected_points);
    } catch (const core::InputError& e) {
      rope.fail(std::string("(") + pcd.string() + "): " + e.what());
    }
  }
  const size_t n = rope.size();
  if (static_cast<int>(n) != expected_points)
    rope.fail("has " + std::to_string(n) + " points, expected " + std::to_string(expected_points));
  Points points(n);
  for (size_t i = 0; i < n; ++i) points[i] = rope[i].vec3();
  return points;
}

std::array<Eigen::Vector3d, 2> readPair(const JsonReader& j) {
  if (j.size() != 2)
    j.fail("has " + std::to_string(j.size()) + " entries, expected 2 (left, right)");
  return {j[0].vec3(), j[1].vec3()};
}

nlohmann::json toJson(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

}  // namespace

Example exampleFromJson(const nlohmann::json& doc, const std::filesystem::path& file,
                        int expected_points) {
  const JsonReader root(doc, file);
  root.allowOnly({"format", "version", "name", "scene", "states", "actions", "label", "fit"});
  if (root.has("format") && root.at("format").string() != kFormat)
    root.at("format").fail("is \"" + root.at("format").string() + "\", expected \"" + kFormat +
                           "\"");
  if (root.has("version") && root.at("version").integer() != kVersion)
    root.at("version").fail("is " + std::to_string(root.at("version").integer()) + ", expected " +
                            std::to_string(kVersion));
  Example ex;
  ex.name = root.at("name").string();
  if (ex.name.empty()) root.at("name").fail("is empty");
  ex.scene = root.at("scene").string();
  if (root.has("label")) ex.label = root.at("label").raw();

  const JsonReader states = root.at("states");
  if (states.size() < 2)
    states.fail("has " + std::to_string(states.size()) +
                " states, expected at least 2 (an example is a time series)");
  for (size_t s = 0; s < states.size(); ++s) {
    const JsonReader st = states[s];
    st.allowOnly({"rope", "grippers", "joints"});
    State state;
    state.rope = readRope(st.at("rope"), expected_points);
    state.grippers = readPair(st.at("grippers"));
    const JsonReader joints = st.at("joints");
    if (!joints.raw().is_object())
      joints.fail(std::string("is ") + joints.raw().type_name() +
                  ", expected an object {name: radians}");
    std::vector<std::string> names;
    for (const auto& [name, value] : joints.raw().items()) {
      names.push_back(name);
      state.joints.push_back(joints.at(name).number());
    }
    if (s == 0) {
      ex.joint_names = names;
    } else if (names != ex.joint_names) {
      // Name the first joint that differs from state 0.
      for (const std::string& n : names)
        if (std::find(ex.joint_names.begin(), ex.joint_names.end(), n) == ex.joint_names.end())
          joints.at(n).fail("is not a joint of states[0]");
      joints.fail("lacks joints that states[0] has");
    }
    ex.states.push_back(std::move(state));
  }

  const JsonReader actions = root.at("actions");
  if (actions.size() != states.size() - 1)
    actions.fail("has " + std::to_string(actions.size()) + " entries, expected " +
                 std::to_string(states.size() - 1) + " (one between consecutive states)");
  for (size_t a = 0; a < actions.size(); ++a) {
    const JsonReader act = actions[a];
    act.allowOnly({"grippers"});
    ex.actions.push_back(Action{readPair(act.at("grippers"))});
  }
  return ex;
}

Example loadExample(const std::filesystem::path& path, int expected_points) {
  return exampleFromJson(readJsonFile(path), path, expected_points);
}

nlohmann::json exampleToJson(const Example& ex) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["name"] = ex.name;
  j["scene"] = ex.scene.string();
  nlohmann::json states = nlohmann::json::array();
  for (const State& s : ex.states) {
    nlohmann::json rope = nlohmann::json::array();
    for (const auto& p : s.rope) rope.push_back(toJson(p));
    nlohmann::json joints = nlohmann::json::object();
    AUGSCOPE_CHECK(s.joints.size() == ex.joint_names.size(), "%zu joints, %zu names",
                   s.joints.size(), ex.joint_names.size());
    for (size_t i = 0; i < s.joints.size(); ++i) joints[ex.joint_names[i]] = s.joints[i];
    states.push_back(
        {{"rope", rope},
         {"grippers", nlohmann::json::array({toJson(s.grippers[0]), toJson(s.grippers[1])})},
         {"joints", joints}});
  }
  j["states"] = states;
  nlohmann::json actions = nlohmann::json::array();
  for (const Action& a : ex.actions)
    actions.push_back(
        {{"grippers", nlohmann::json::array({toJson(a.grippers[0]), toJson(a.grippers[1])})}});
  j["actions"] = actions;
  if (!ex.label.is_null()) j["label"] = ex.label;
  return j;
}

void saveExample(const Example& example, const std::filesystem::path& path) {
  writeFileAtomically(path, exampleToJson(example).dump(1) + "\n");
}

std::filesystem::path scenePathOf(const Example& example, const std::filesystem::path& file) {
  if (example.scene.is_absolute()) return example.scene;
  return (file.parent_path() / example.scene).lexically_normal();
}

void checkJointNames(const Example& example, const std::vector<std::string>& robot_joints,
                     const std::filesystem::path& file) {
  const std::set<std::string> robot(robot_joints.begin(), robot_joints.end());
  for (const std::string& n : example.joint_names)
    if (!robot.count(n))
      throw core::InputError(file, "states[0].joints." + n + " is not a joint of the robot");
  const std::set<std::string> mine(example.joint_names.begin(), example.joint_names.end());
  for (const std::string& n : robot_joints)
    if (!mine.count(n))
      throw core::InputError(file, "states[0].joints lacks the robot's joint " + n);
}

}  // namespace augment
