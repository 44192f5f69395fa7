#include "augment/recording_fit.h"

#include <cmath>
#include <cstdio>

#include "augment/json_reader.h"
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
  if (!(d.walk_disagreement <= t.max_walk_disagreement))
    out.push_back("the walks from the grippers put the points " +
                  format("%.4g", d.walk_disagreement) + " m apart > " +
                  format("%.4g", t.max_walk_disagreement) +
                  " (the cloud leaves open where some of the rope's length lies)");
  return out;
}

RopeFitInput ropeFitInput(const Scene& scene, const Points& rope_points,
                          const std::array<Eigen::Vector3d, 2>& grippers, const Points* prior,
                          const SignedDistanceField* environment) {
  RopeFitInput in;
  in.cloud = &rope_points;
  in.grippers = grippers;
  in.points = scene.rope.points;
  in.length = scene.rope.length;
  in.radius = scene.rope.radius;
  in.prior = prior;
  in.environment = environment;
  return in;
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
    fits[k].fit =
        fitRope(ropeFitInput(scene, fits[k].filtered.points, raw.example.states[k].grippers,
                             k > 0 ? &fits[k - 1].fit.rope : nullptr,
                             exclusion != nullptr ? exclusion->environment() : nullptr),
                options.fit);
    if (!fits[k].fit.error.empty()) fail(k, fits[k].fit.error);
    fits[k].rejections = fitRejections(fits[k].fit.diagnostics, scene.fit);
  }
  return fits;
}

nlohmann::json fittedRecordingJson(const RawRecording& raw, const std::vector<StateFit>& fits,
                                   const std::filesystem::path& raw_reference) {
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
                      {"walk_disagreement", d.walk_disagreement},
                      {"from_prior", d.from_prior},
                      {"occluded", occluded},
                      {"rejections", fits[k].rejections}});
  }
  nlohmann::json j = exampleToJson(example);
  j["fit"] = {{"method", "augscope fit-rope"}, {"raw", raw_reference.string()}, {"states", states}};
  return j;
}

std::optional<RecordedFit> readRecordedFit(const std::filesystem::path& fitted_file,
                                           int rope_points) {
  const nlohmann::json doc = readJsonFile(fitted_file);
  if (!doc.is_object() || !doc.contains("fit")) return std::nullopt;
  const nlohmann::json& fit = doc["fit"];
  const auto bad = [&](const std::string& why) { return core::InputError(fitted_file, why); };
  if (!fit.is_object() || !fit.contains("raw") || !fit["raw"].is_string())
    throw bad("fit.raw is missing (a recording fitted before 2026-12-24: fit it again)");
  if (!fit.contains("states") || !fit["states"].is_array()) throw bad("fit.states is not a list");
  RecordedFit out;
  const std::filesystem::path raw = fit["raw"].get<std::string>();
  out.raw = raw.is_absolute() ? raw : fitted_file.parent_path() / raw;
  out.clouds = loadRawRecording(out.raw, rope_points).clouds;
  if (fit["states"].size() != out.clouds.size())
    throw bad("fit.states has " + std::to_string(fit["states"].size()) + " states, " +
              out.raw.string() + " " + std::to_string(out.clouds.size()));
  for (size_t k = 0; k < fit["states"].size(); ++k) {
    if (!fit["states"][k].is_object())
      throw bad("fit.states[" + std::to_string(k) + "] is not an object");
    const nlohmann::json& spans = fit["states"][k].value("occluded", nlohmann::json::array());
    std::vector<OccludedSpan>& state = out.occluded.emplace_back();
    for (const nlohmann::json& span : spans) {
      if (!span.is_array() || span.size() != 2 || !span[0].is_number() || !span[1].is_number())
        throw bad("fit.states[" + std::to_string(k) + "].occluded holds a span that is not [a, b]");
      state.push_back({span[0].get<double>(), span[1].get<double>()});
    }
  }
  return out;
}

}  // namespace augment
