#include "pipeline/evaluation_scores.h"

#include <cmath>
#include <limits>

#include "augment/json_reader.h"
#include "core/input_error.h"

namespace pipeline {
namespace {

using augment::JsonReader;
using augment::ScoredExample;

nlohmann::json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

double numberFrom(const JsonReader& r) {
  if (r.raw().is_string()) {
    const std::string s = r.raw().get<std::string>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  return r.number();
}

template <typename Vector>
nlohmann::json numbers(const Vector& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(number(v[i]));
  return a;
}

template <int N>
Eigen::Matrix<double, N, 1> vectorFrom(const JsonReader& r) {
  if (r.size() != N)
    r.fail("has " + std::to_string(r.size()) + " values, expected " + std::to_string(N));
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = numberFrom(r[i]);
  return v;
}

nlohmann::json scoreJson(const ScoredExample& e) {
  nlohmann::json ropes = nlohmann::json::array();
  for (const augment::Points& rope : e.ropes) {
    nlohmann::json points = nlohmann::json::array();
    for (const Eigen::Vector3d& p : rope) points.push_back(numbers(p));
    ropes.push_back(std::move(points));
  }
  return {{"method", e.method},
          {"run", e.run},
          {"example", e.example},
          {"index", e.index},
          {"accepted", e.accepted},
          {"used", e.used},
          {"tangent", numbers(e.tangent)},
          {"resim",
           {{"mean", number(e.resim.mean)},
            {"max", number(e.resim.max)},
            {"settled", e.resim.settled}}},
          {"relevance",
           {{"contact_kept", number(e.relevance.contact_kept)},
            {"original_contacts", e.relevance.original_contacts},
            {"delta_min_distance", number(e.relevance.delta_min_distance)},
            {"in_workspace", number(e.relevance.in_workspace)}}},
          {"ropes", std::move(ropes)}};
}

ScoredExample scoreFrom(const JsonReader& r) {
  ScoredExample e;
  e.method = r.at("method").string();
  e.run = r.at("run").string();
  e.example = r.at("example").string();
  e.index = r.at("index").integer();
  e.accepted = r.at("accepted").boolean();
  e.used = r.at("used").boolean();
  e.tangent = vectorFrom<6>(r.at("tangent"));
  const JsonReader resim = r.at("resim");
  e.resim.mean = numberFrom(resim.at("mean"));
  e.resim.max = numberFrom(resim.at("max"));
  e.resim.settled = resim.at("settled").boolean();
  const JsonReader relevance = r.at("relevance");
  e.relevance.contact_kept = numberFrom(relevance.at("contact_kept"));
  e.relevance.original_contacts = relevance.at("original_contacts").integer();
  e.relevance.delta_min_distance = numberFrom(relevance.at("delta_min_distance"));
  e.relevance.in_workspace = numberFrom(relevance.at("in_workspace"));
  const JsonReader ropes = r.at("ropes");
  for (size_t s = 0; s < ropes.size(); ++s) {
    const JsonReader rope = ropes[s];
    augment::Points points;
    points.reserve(rope.size());
    for (size_t i = 0; i < rope.size(); ++i) points.push_back(vectorFrom<3>(rope[i]));
    e.ropes.push_back(std::move(points));
  }
  return e;
}

}  // namespace

nlohmann::json scoresJson(const std::vector<ScoredRun>& runs) {
  nlohmann::json list = nlohmann::json::array();
  for (const ScoredRun& run : runs) {
    nlohmann::json augmentations = nlohmann::json::array();
    for (const ScoredExample& e : run.augmentations) augmentations.push_back(scoreJson(e));
    list.push_back({{"position", run.position},
                    {"file", run.file},
                    {"transform_bounds",
                     {{"translation_min", numbers(run.bounds.translation_min)},
                      {"translation_max", numbers(run.bounds.translation_max)},
                      {"rotation_min", numbers(run.bounds.rotation_min)},
                      {"rotation_max", numbers(run.bounds.rotation_max)}}},
                    {"original", run.original ? scoreJson(*run.original) : nullptr},
                    {"augmentations", std::move(augmentations)}});
  }
  return {{"format", kScoresFormat}, {"version", 1}, {"runs", std::move(list)}};
}

std::vector<ScoredRun> readScores(const std::filesystem::path& file) {
  const nlohmann::json doc = augment::readJsonFile(file);
  const JsonReader root(doc, file);
  if (root.at("format").string() != kScoresFormat) {
    root.at("format").fail(std::string("is not ") + kScoresFormat);
  }
  if (root.at("version").integer() != 1) root.at("version").fail("is not 1");
  std::vector<ScoredRun> runs;
  const JsonReader list = root.at("runs");
  for (size_t i = 0; i < list.size(); ++i) {
    const JsonReader r = list[i];
    ScoredRun run;
    run.position = r.at("position").integer();
    run.file = r.at("file").string();
    const JsonReader b = r.at("transform_bounds");
    run.bounds.translation_min = vectorFrom<3>(b.at("translation_min"));
    run.bounds.translation_max = vectorFrom<3>(b.at("translation_max"));
    run.bounds.rotation_min = vectorFrom<3>(b.at("rotation_min"));
    run.bounds.rotation_max = vectorFrom<3>(b.at("rotation_max"));
    if (!r.at("original").raw().is_null()) run.original = scoreFrom(r.at("original"));
    const JsonReader augmentations = r.at("augmentations");
    for (size_t k = 0; k < augmentations.size(); ++k)
      run.augmentations.push_back(scoreFrom(augmentations[k]));
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace pipeline
