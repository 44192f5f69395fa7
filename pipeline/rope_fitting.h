// fit-rope with a loaded scene, as the `fit-rope` command and the Python module's Scene.fit_rope
// and Scene.fit_cloud run it: the scene's checks (its grippers hold the rope's ends; a recording's
// joints are the robot's), the exclusion of cloud points inside the environment or a gripper link
// (augment/cloud_exclusion.h), then augment/recording_fit.h's filter and fit.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "augment/cloud_exclusion.h"
#include "augment/raw_recording.h"
#include "augment/recording_fit.h"
#include "pipeline/augment_pipeline.h"

namespace pipeline {

// Every state of `raw`, in order, each with the previous fit as its prior; the filtering runs on
// `threads` threads (0: all cores) and gives the same result for every count. Throws
// core::InputError for a scene or recording fit-rope cannot use and for a cloud without a rope.
std::vector<augment::StateFit> fitRawRecording(const SceneResources& resources,
                                               const augment::RawRecording& raw, int threads);

// One cloud (a camera frame) at a time, as a live camera loop fits them: the exclusion's gripper
// link meshes are read once, when the fitter is made, not for every frame.
class CloudFitter {
 public:
  explicit CloudFitter(std::shared_ptr<const SceneResources> resources);

  // World frame: joints in the robot's jointNames() order (empty: its home joints), prior: the
  // previous frame's fitted points or null. `label` names the cloud in a core::InputError (a
  // non-finite point, no rope in it). Thread-safe: the fitter is not changed by a fit.
  augment::StateFit fit(const augment::Points& cloud,
                        const std::array<Eigen::Vector3d, 2>& grippers,
                        const std::vector<double>& joints, const augment::Points* prior,
                        const std::string& label) const;

 private:
  std::shared_ptr<const SceneResources> resources_;
  augment::CloudExclusion exclusion_;
};

}  // namespace pipeline
