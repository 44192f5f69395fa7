#include "pipeline/rope_fitting.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/input_error.h"
#include "pipeline/parallel_for.h"

namespace pipeline {
namespace {

// fit-rope places the fitted points from gripper to gripper, so the grippers must hold the ends.
void checkGrippersHoldTheEnds(const augment::Scene& scene) {
  const augment::RobotSpec& spec = scene.robot;
  if (spec.grippers[0].rope_index != 0 || spec.grippers[1].rope_index != scene.rope.points - 1)
    throw core::InputError(scene.file, "robot.grippers hold rope points " +
                                           std::to_string(spec.grippers[0].rope_index) + " and " +
                                           std::to_string(spec.grippers[1].rope_index) +
                                           ", fit-rope needs the rope's ends (0 and " +
                                           std::to_string(scene.rope.points - 1) + ")");
}

const augment::RobotModel* robotOf(const SceneResources& resources) {
  return resources.robot ? &*resources.robot : nullptr;
}

// State k's joints in the robot's order (its home joints where the recording names none).
std::vector<double> robotOrder(const augment::RobotModel& robot, const augment::Example& example,
                               int k) {
  std::vector<double> q = robot.homeJoints();
  const std::vector<std::string> names = robot.jointNames();
  for (size_t i = 0; i < names.size(); ++i) {
    const auto it = std::find(example.joint_names.begin(), example.joint_names.end(), names[i]);
    if (it != example.joint_names.end())
      q[i] = example.states[k].joints[it - example.joint_names.begin()];
  }
  return q;
}

}  // namespace

std::vector<augment::StateFit> fitRawRecording(const SceneResources& resources,
                                               const augment::RawRecording& raw, int threads) {
  if (threads < 0) throw core::InputError("threads is negative, expected >= 0");
  checkGrippersHoldTheEnds(resources.scene);
  std::vector<std::vector<double>> joints;
  const augment::RobotModel* robot = robotOf(resources);
  if (robot != nullptr) {
    augment::checkJointNames(raw.example, robot->jointNames(), raw.file);
    for (size_t k = 0; k < raw.example.states.size(); ++k)
      joints.push_back(robotOrder(*robot, raw.example, static_cast<int>(k)));
  } else {
    joints.resize(raw.example.states.size());  // no links to exclude: the environment only
  }
  const augment::RecordingFitOptions options;
  const augment::CloudExclusion exclusion(&resources.sdf, options.environment_margin, robot);
  return augment::fitRecording(
      raw, resources.scene, &exclusion, joints, options,
      [&](int count, const std::function<void(int)>& work) { parallelFor(count, threads, work); });
}

CloudFitter::CloudFitter(std::shared_ptr<const SceneResources> resources)
    : resources_(std::move(resources)),
      exclusion_(&resources_->sdf, augment::RecordingFitOptions().environment_margin,
                 robotOf(*resources_)) {}

augment::StateFit CloudFitter::fit(const augment::Points& cloud,
                                   const std::array<Eigen::Vector3d, 2>& grippers,
                                   const std::vector<double>& joints, const augment::Points* prior,
                                   const std::string& label) const {
  const augment::Scene& scene = resources_->scene;
  checkGrippersHoldTheEnds(scene);
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud[i].allFinite())
      throw core::InputError(label + ": point " + std::to_string(i) + " is not finite");
  }
  for (const Eigen::Vector3d& g : grippers) {
    if (!g.allFinite()) throw core::InputError(label + ": a gripper position is not finite");
  }
  if (prior != nullptr && static_cast<int>(prior->size()) != scene.rope.points)
    throw core::InputError(label + ": the prior has " + std::to_string(prior->size()) +
                           " points, the scene's rope " + std::to_string(scene.rope.points));
  const augment::RobotModel* robot = robotOf(*resources_);
  std::vector<double> q = joints;
  if (robot != nullptr && q.empty()) q = robot->homeJoints();
  if (robot != nullptr && q.size() != robot->jointNames().size())
    throw core::InputError(label + ": " + std::to_string(q.size()) + " joints, the robot has " +
                           std::to_string(robot->jointNames().size()));
  // The method of fitRecording for one state (its filter, exclusion and fit, the same options).
  const augment::RecordingFitOptions options;
  augment::StateFit out;
  out.filtered = augment::filterRopeCloud(cloud, options.filter, exclusion_.forState(q));
  if (!out.filtered.error.empty()) throw core::InputError(label + ": " + out.filtered.error);
  out.fit = augment::fitRope(
      augment::ropeFitInput(scene, out.filtered.points, grippers, prior, exclusion_.environment()),
      options.fit);
  if (!out.fit.error.empty()) throw core::InputError(label + ": " + out.fit.error);
  out.rejections = augment::fitRejections(out.fit.diagnostics, scene.fit);
  return out;
}

}  // namespace pipeline
