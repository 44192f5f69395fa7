#include "augment/example_checks.h"

#include <cmath>
#include <map>
#include <string>

#include "augment/robot.h"
#include "augment/text_format.h"
#include "core/input_error.h"

namespace augment {
namespace {

bool insideGrownBox(const Eigen::Vector3d& p, const SdfSettings& box, double grow) {
  return (p.array() >= box.min.array() - grow).all() && (p.array() <= box.max.array() + grow).all();
}

std::string point(const Eigen::Vector3d& p) {
  return format("(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
}

}  // namespace

void checkExampleFitsScene(const Example& example, const Scene& scene, const RobotModel* robot,
                           const std::filesystem::path& file) {
  const double h = scene.rope.length / (scene.rope.points - 1);
  const double grow = scene.rope.length;
  const std::string box = format("the scene's SDF box grown by the rope length %.3g m: %s to %s",
                                 grow, point(Eigen::Vector3d(scene.sdf.min.array() - grow)).c_str(),
                                 point(Eigen::Vector3d(scene.sdf.max.array() + grow)).c_str());
  for (size_t k = 0; k < example.states.size(); ++k) {
    const State& s = example.states[k];
    const std::string where = "states[" + std::to_string(k) + "]";
    for (size_t i = 0; i < s.rope.size(); ++i) {
      if (!insideGrownBox(s.rope[i], scene.sdf, grow)) {
        throw core::InputError(file, where + ".rope[" + std::to_string(i) + "] " +
                                         point(s.rope[i]) + " is outside " + box);
      }
      if (i == 0) continue;
      const double length = (s.rope[i] - s.rope[i - 1]).norm();
      if (!(std::abs(length / h - 1) <= kMaxSegmentStrain)) {
        throw core::InputError(
            file, format("%s.rope segment %zu-%zu is %.4g m long; the scene's rope has "
                         "segments of %.4g m (within %.0f%%)",
                         where.c_str(), i - 1, i, length, h, 100 * kMaxSegmentStrain));
      }
    }
    for (int g = 0; g < 2; ++g) {
      if (!insideGrownBox(s.grippers[g], scene.sdf, grow)) {
        throw core::InputError(file, where + ".grippers[" + std::to_string(g) + "] " +
                                         point(s.grippers[g]) + " is outside " + box);
      }
    }
  }
  for (size_t k = 0; k < example.actions.size(); ++k) {
    for (int g = 0; g < 2; ++g) {
      const Eigen::Vector3d& p = example.actions[k].grippers[g];
      if (!insideGrownBox(p, scene.sdf, grow)) {
        throw core::InputError(file, "actions[" + std::to_string(k) + "].grippers[" +
                                         std::to_string(g) + "] " + point(p) + " is outside " +
                                         box);
      }
    }
  }
  if (robot == nullptr || example.joint_names.empty()) return;
  std::map<std::string, const JointInfo*> limits;
  for (const JointInfo& j : robot->joints()) limits[j.name] = &j;
  constexpr double kSlack = 1e-6;  // radians
  for (size_t k = 0; k < example.states.size(); ++k) {
    const State& s = example.states[k];
    for (size_t i = 0; i < s.joints.size() && i < example.joint_names.size(); ++i) {
      const auto it = limits.find(example.joint_names[i]);
      if (it == limits.end()) continue;  // checkJointNames names it
      const JointInfo& j = *it->second;
      if (!(s.joints[i] >= j.lower - kSlack && s.joints[i] <= j.upper + kSlack)) {
        throw core::InputError(file,
                               format("states[%zu].joints.%s is %.6g rad, outside its URDF limits "
                                      "[%.6g, %.6g]",
                                      k, j.name.c_str(), s.joints[i], j.lower, j.upper));
      }
    }
  }
}

}  // namespace augment
