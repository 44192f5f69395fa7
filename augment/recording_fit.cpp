#include "augment/recording_fit.h"

#include <cmath>
#include <cstdio>

#include "augment/text_format.h"
#include "core/input_error.h"

namespace augment {

std::vector<std::string> fitRejections(const RopeFitDiagnostics& d, const FitThresholds& t) {
  std::vector<std::string> out;
  if (!(d.residual_mean <= t.max_residual_mean))
    out.push_back("residual mean " + format("%.4g", d.residual_mean) + " m > " +
                  format("%.4g", t.max_residual_mean));
  if (!(d.residual_max <= t.max_residual_max))
    out.push_back("residual max " + format("%.4g", d.residual_max) + " m > " +
                  format("%.4g", t.max_residual_max));
  if (!(d.coverage >= t.min_coverage))
    out.push_back("coverage " + format("%.4g", d.coverage) + " < " +
                  format("%.4g", t.min_coverage));
  if (!(std::abs(d.stretch - 1) <= t.max_stretch))
    out.push_back("stretch " + format("%.4g", d.stretch) + " beyond 1 ± " +
                  format("%.4g", t.max_stretch));
  return out;
}

std::vector<StateFit> fitRecording(const RawRecording& raw, const Scene& scene,
                                   const CloudExclusion* exclusion,
                                   const std::vector<std::vector<double>>& joints,
                                   const RecordingFitOptions& options, const ForEach& for_each) {
  const int n = static_cast<int>(raw.clouds.size());
  std::vector<StateFit> fits(n);
  const auto filter = [&](int k) {
    std::function<bool(const Eigen::Vector3d&)> excluded;
    if (exclusion != nullptr) excluded = exclusion->forState(joints.at(k));
    fits[k].filtered = filterRopeCloud(raw.clouds[k], options.filter, excluded);
  };
  if (for_each) {
    for_each(n, filter);
  } else {
    for (int k = 0; k < n; ++k) filter(k);
  }
  const auto fail = [&](int k, const std::string& why) {
    throw core::InputError(raw.file, "states[" + std::to_string(k) + "].rope.cloud (" +
                                         raw.cloud_names[k] + "): " + why);
  };
  for (int k = 0; k < n; ++k) {
    if (!fits[k].filtered.error.empty()) fail(k, fits[k].filtered.error);
    RopeFitInput in;
    in.cloud = &fits[k].filtered.points;
    in.grippers = raw.example.states[k].grippers;
    in.points = scene.rope.points;
    in.length = scene.rope.length;
    in.radius = scene.rope.radius;
    in.prior = k > 0 ? &fits[k - 1].fit.rope : nullptr;
    fits[k].fit = fitRope(in, options.fit);
    if (!fits[k].fit.error.empty()) fail(k, fits[k].fit.error);
    fits[k].rejections = fitRejections(fits[k].fit.diagnostics, scene.fit);
  }
  return fits;
}

nlohmann::json fittedRecordingJson(const RawRecording& raw, const std::vector<StateFit>& fits) {
  Example example = raw.example;
  nlohmann::json states = nlohmann::json::array();
  for (size_t k = 0; k < fits.size(); ++k) {
    example.states[k].rope = fits[k].fit.rope;
    const RopeFitDiagnostics& d = fits[k].fit.diagnostics;
    nlohmann::json occluded = nlohmann::json::array();
    for (const OccludedSpan& span : d.occluded) occluded.push_back({span.begin, span.end});
    const FilteredCloud& f = fits[k].filtered;
    states.push_back({{"cloud", raw.cloud_names[k]},
                      {"raw_points", f.raw},
                      {"after_voxel", f.after_voxel},
                      {"after_exclusion", f.after_exclusion},
                      {"after_outliers", f.after_outliers},
                      {"clusters", f.clusters},
                      {"rope_points", f.points.size()},
                      {"residual_mean", d.residual_mean},
                      {"residual_max", d.residual_max},
                      {"coverage", d.coverage},
                      {"stretch", d.stretch},
                      {"from_prior", d.from_prior},
                      {"occluded", occluded},
                      {"rejections", fits[k].rejections}});
  }
  nlohmann::json j = exampleToJson(example);
  j["fit"] = {{"method", "augscope fit-rope"}, {"states", states}};
  return j;
}

}  // namespace augment
