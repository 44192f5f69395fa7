#include "viz/evaluation_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "augment/json_reader.h"
#include "core/input_error.h"
#include "render/image_io.h"
#include "viz/evaluation_figures.h"

namespace viz {

const std::vector<std::string> kMethodOrder = {"none",          "gaussian", "paper",
                                               "paper+learned", "contact",  "contact+learned"};

namespace {

namespace fs = std::filesystem;
using augment::Interval;
using augment::MethodSummary;
using augment::ScoredExample;

// Display: metres as mm, radians as rad, shares as shares.
std::string cell(const augment::MetricInfo& m, const Interval& in) {
  if (std::isnan(in.value)) return "n/a";
  const double k = m.unit == "m" ? 1000 : 1;
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.3g [%.3g, %.3g]", k * in.value, k * in.lo, k * in.hi);
  return buf;
}

std::string header(const augment::MetricInfo& m) {
  const std::string unit = m.unit == "m" ? " (mm)" : m.unit == "rad" ? " (rad)" : "";
  return std::string(m.title) + unit;
}

// A Markdown table of some metrics, one row per method.
std::string table(const std::vector<MethodSummary>& summaries, const std::vector<int>& metrics) {
  std::ostringstream t;
  t << "| method | n |";
  for (int id : metrics) t << " " << header(augment::kMetrics[id]) << " |";
  t << "\n|---|---|";
  for (size_t i = 0; i < metrics.size(); ++i) t << "---|";
  t << "\n";
  for (const MethodSummary& s : summaries) {
    t << "| " << s.method << " | " << s.used << " |";
    for (int id : metrics) t << " " << cell(augment::kMetrics[id], s.metrics[id]) << " |";
    t << "\n";
  }
  return t.str();
}

nlohmann::json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nullptr;
}

std::string csvNumber(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string summaryCsv(const std::vector<MethodSummary>& summaries) {
  std::ostringstream c;
  c << "method,total,accepted,used";
  for (const augment::MetricInfo& m : augment::kMetrics)
    c << "," << m.key << "," << m.key << "_lo," << m.key << "_hi," << m.key << "_n";
  c << "\n";
  for (const MethodSummary& s : summaries) {
    c << s.method << "," << s.total << "," << s.accepted << "," << s.used;
    for (const Interval& in : s.metrics)
      c << "," << csvNumber(in.value) << "," << csvNumber(in.lo) << "," << csvNumber(in.hi) << ","
        << in.n;
    c << "\n";
  }
  return c.str();
}

std::string examplesCsv(const std::vector<ScoredExample>& scored) {
  std::ostringstream c;
  c << "method,run,example,index,accepted,used,resim_mean,resim_max,settled,contact_kept,"
       "original_contacts,delta_min_distance,in_workspace,tx,ty,tz,rx,ry,rz\n";
  for (const ScoredExample& e : scored) {
    c << e.method << "," << e.run << "," << e.example << "," << e.index << ","
      << (e.accepted ? 1 : 0) << "," << (e.used ? 1 : 0) << "," << csvNumber(e.resim.mean) << ","
      << csvNumber(e.resim.max) << "," << (e.resim.settled ? 1 : 0) << ","
      << csvNumber(e.relevance.contact_kept) << "," << e.relevance.original_contacts << ","
      << csvNumber(e.relevance.delta_min_distance) << "," << csvNumber(e.relevance.in_workspace);
    for (int a = 0; a < 6; ++a) c << "," << csvNumber(e.tangent[a]);
    c << "\n";
  }
  return c.str();
}

nlohmann::json summaryJson(const std::vector<MethodSummary>& summaries, const EvaluateOptions& c) {
  nlohmann::json methods = nlohmann::json::array();
  for (const MethodSummary& s : summaries) {
    nlohmann::json metrics = nlohmann::json::object();
    for (int id = 0; id < augment::kMetricCount; ++id) {
      const Interval& in = s.metrics[id];
      metrics[std::string(augment::kMetrics[id].key)] = {{"value", numberOrNull(in.value)},
                                                         {"lo", numberOrNull(in.lo)},
                                                         {"hi", numberOrNull(in.hi)},
                                                         {"n", in.n},
                                                         {"unit", augment::kMetrics[id].unit}};
    }
    methods.push_back({{"method", s.method},
                       {"total", s.total},
                       {"accepted", s.accepted},
                       {"used", s.used},
                       {"metrics", metrics}});
  }
  return {{"format", "augscope.evaluation"},
          {"version", 1},
          {"seed", c.seed},
          {"bootstrap", c.bootstrap},
          {"include_rejected", c.include_rejected},
          {"interval", "95% bootstrap percentile interval"},
          {"impossible_error", augment::kImpossibleError},
          {"transform_bins", augment::kTransformBins},
          {"map_cell", augment::kMapCell},
          {"methods", methods}};
}

}  // namespace

std::string writeEvaluation(const std::vector<ScoredExample>& scored,
                            const augment::TransformBounds& bounds, const augment::Scene& scene,
                            const EvaluateOptions& c) {
  augment::SummaryOptions options;
  options.bounds = bounds;
  options.workspace = scene.workspace;
  options.bootstrap = c.bootstrap;
  std::vector<MethodSummary> summaries;
  std::vector<std::string> methods;
  for (size_t m = 0; m < kMethodOrder.size(); ++m) {
    std::vector<const ScoredExample*> of;
    for (const ScoredExample& e : scored)
      if (e.method == kMethodOrder[m]) of.push_back(&e);
    if (of.empty()) continue;
    options.seed = c.seed + m;  // one stream per method: adding a method changes no other row
    summaries.push_back(augment::summarize(of, options));
    methods.push_back(kMethodOrder[m]);
  }
  std::vector<const ScoredExample*> worst;
  for (const ScoredExample& e : scored)
    if (e.method != "none" && e.used) worst.push_back(&e);
  std::stable_sort(worst.begin(), worst.end(), [](const ScoredExample* a, const ScoredExample* b) {
    return a->resim.mean > b->resim.mean;
  });
  if (static_cast<int>(worst.size()) > c.worst) worst.resize(c.worst);
  const cv::Mat histogram = resimHistogramFigure(methods, scored);
  const cv::Mat map = topDownMapFigure(scene, methods, scored);

  // Write (the JSON table last: a complete evaluation.json means complete outputs).
  const fs::path dir = c.out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw core::InputError(dir, "cannot create the output folder: " + ec.message());
  const std::string quality =
      table(summaries, {augment::kAcceptedShare, augment::kResimMean, augment::kResimMax,
                        augment::kImpossibleShare, augment::kContactKept,
                        augment::kDeltaMinDistance, augment::kInWorkspace});
  const std::string diversity =
      table(summaries, {augment::kSpreadTx, augment::kSpreadTy, augment::kSpreadTz,
                        augment::kSpreadRx, augment::kSpreadRy, augment::kSpreadRz,
                        augment::kTransformCoverage, augment::kMapCoverage});
  std::string worst_text;
  for (const ScoredExample* e : worst)
    worst_text += e->run + " --aug " + std::to_string(e->index) + "\n";
  const render::Provenance provenance = {{"augscope:command", "evaluate"},
                                         {"augscope:seed", std::to_string(c.seed)}};
  render::writePng(dir / "resim_histogram.png", histogram, provenance);
  render::writePng(dir / "map.png", map, provenance);
  augment::writeFileAtomically(dir / "worst.txt", worst_text);
  augment::writeFileAtomically(dir / "examples.csv", examplesCsv(scored));
  augment::writeFileAtomically(dir / "evaluation.csv", summaryCsv(summaries));
  augment::writeFileAtomically(dir / "evaluation.json", summaryJson(summaries, c).dump(2) + "\n");

  const char* which = c.include_rejected ? "all examples" : "accepted examples";
  std::ostringstream text;
  text << "Validity and relevance (" << which << "; value [95% interval]):\n"
       << quality << "\nDiversity (" << which << "):\n"
       << diversity << "\nworst by re-simulation error (" << (dir / "worst.txt").string() << "):\n";
  for (const ScoredExample* e : worst) {
    char line[64];
    std::snprintf(line, sizeof line, "  %.1f mm  ", 1000 * e->resim.mean);
    text << line << e->method << "  " << e->run << " --aug " << e->index << "\n";
  }
  text << "wrote " << dir.string() << "\n";
  return text.str();
}

}  // namespace viz
