// Recording fit: `augscope fit-rope`'s method over a whole raw recording (raw_recording.h). Each
// state's cloud is filtered (cloud_filter.h, with cloud_exclusion.h's predicate for its joints);
// then the states are fitted in order (rope_fit.h), each with the previous state's fit as its
// prior. A cloud that gives no rope (empty, no rope-sized cluster, far from both grippers) is bad
// input: core::InputError "FILE: states[k].rope.cloud (NAME): why". A state whose diagnostics pass
// a scene threshold (Scene::fit) is an outcome: its reasons are listed, one phrase each.
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "augment/cloud_exclusion.h"
#include "augment/cloud_filter.h"
#include "augment/raw_recording.h"
#include "augment/rope_fit.h"
#include "augment/scene.h"

namespace augment {

struct RecordingFitOptions {
  CloudFilterOptions filter;
  RopeFitOptions fit;
  double environment_margin = 0.01;  // metres inside the environment before a point is dropped
};

struct StateFit {
  FilteredCloud filtered;
  RopeFit fit;
  std::vector<std::string> rejections;  // empty: within the scene's thresholds
};

// The fit of one state's filtered rope points held by grippers, with the scene's rope, the
// previous state's fit (or null) as prior and the scene's field (or null: no push-out, no
// settling, rope_fit.h steps 2 and 4): fitRope's input as fitRecording gives it.
RopeFitInput ropeFitInput(const Scene& scene, const Points& rope_points,
                          const std::array<Eigen::Vector3d, 2>& grippers, const Points* prior,
                          const SignedDistanceField* environment);

// Why a fit's diagnostics pass the scene's thresholds, one phrase each (empty: within them).
std::vector<std::string> fitRejections(const RopeFitDiagnostics& diagnostics,
                                       const FitThresholds& thresholds);

// Runs work(i) for every i in [0, count), in any order and on any threads (results go to slot i).
using ForEach = std::function<void(int count, const std::function<void(int)>& work)>;

// joints[k]: state k's joints in RobotModel::jointNames order (may be empty without exclusion).
// The returned states' ropes are written into `raw.example` by fittedExample.
std::vector<StateFit> fitRecording(const RawRecording& raw, const Scene& scene,
                                   const CloudExclusion* exclusion,
                                   const std::vector<std::vector<double>>& joints,
                                   const RecordingFitOptions& options,
                                   const ForEach& for_each = {});

// The standard recording: the raw one with the fitted ropes, and the diagnostics under "fit", with
// "raw": raw_reference (the raw recording as seen from where the fitted one is written).
nlohmann::json fittedRecordingJson(const RawRecording& raw, const std::vector<StateFit>& fits,
                                   const std::filesystem::path& raw_reference);

// What a fitted recording keeps of its fit, for drawing it (`render --cloud`): every state's raw
// cloud (read again from the raw recording its "fit.raw" names, relative to the fitted file's
// folder) and the spans of the rope the fit bridged. nullopt: the recording has no "fit" block.
// Throws core::InputError naming the file for a malformed block or an unreadable raw recording.
struct RecordedFit {
  std::filesystem::path raw;
  std::vector<Points> clouds;
  std::vector<std::vector<OccludedSpan>> occluded;
};
std::optional<RecordedFit> readRecordedFit(const std::filesystem::path& fitted_file,
                                           int rope_points);

}  // namespace augment
