// `augscope evaluate RUN_DIR… --out DIR [--seed S] [--bootstrap N] [--worst N] [-j threads]`:
// scores every augmentation of the given runs (augmentations.json, run folders or batch folders)
// and the original examples they came from for validity (re-simulation error), relevance (contacts
// kept, min-distance change, workspace) and diversity (transform spread and coverage, map
// coverage), as defined in augment/evaluation.h. One row per method: none (the originals),
// gaussian, optimize, optimize+learned (optimize with a learned validity model). Writes
//   DIR/evaluation.csv, DIR/evaluation.json  the comparison table (value, 95% interval, n)
//   DIR/examples.csv                         every scored example
//   DIR/resim_histogram.png                  re-simulation error per method
//   DIR/map.png                              where each method's ropes ended up, from above
//   DIR/worst.txt                            the worst scored augmentations, one "RUN --aug N"
//                                            per line: `augscope render $(sed -n 1p worst.txt)
//                                            --out w.png` or `augscope inspect … --aug N` opens one
// and prints the table. All runs must be of one scene. Every file goes through a temporary name.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "augment/evaluation.h"
#include "augment/input_error.h"
#include "augment/json_reader.h"
#include "commands.h"
#include "evaluate_runs.h"
#include "evaluation_figures.h"
#include "render/image_io.h"
#include "run_data.h"

namespace app {
namespace {

namespace fs = std::filesystem;
using augment::Interval;
using augment::MethodSummary;
using augment::ScoredExample;

const std::vector<std::string> kMethodOrder = {"none", "gaussian", "optimize", "optimize+learned"};

std::string methodOf(const augment::RunSettings& s) {
  if (s.augment.method == augment::Method::kGaussian) return "gaussian";
  return s.valid_model.empty() ? "optimize" : "optimize+learned";
}

// A job: score one example against its original.
struct Job {
  const RunData* run;
  const augment::Example* example;  // the original itself for "none"
  ScoredExample score;
};

void scoreAll(std::vector<Job>& jobs, int threads) {
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      Job& j = jobs[i];
      const SceneResources& r = *j.run->resources;
      j.score.resim = augment::resimulationError(r.sdf, augment::ropeSimSettings(r.scene),
                                                 augment::heldIndices(r.scene), *j.example);
      j.score.relevance =
          augment::relevance(r.sdf, augment::relevanceRule(r.scene), j.run->original, *j.example);
      for (const augment::State& s : j.example->states) j.score.ropes.push_back(s.rope);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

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

std::string evaluateRuns(const EvaluateOptions& c) {
  // Parse and validate.
  if (c.runs.empty()) throw augment::InputError("evaluate needs at least one run");
  if (c.bootstrap < 0) throw augment::InputError("--bootstrap must be ≥ 0");
  if (c.worst < 0) throw augment::InputError("--worst must be ≥ 0");
  if (c.threads < 0) throw augment::InputError("-j must be ≥ 0 (0: all cores)");
  std::vector<fs::path> files;
  for (const std::string& given : c.runs)
    for (const fs::path& f : runFilesIn(given)) files.push_back(f);
  std::vector<std::unique_ptr<RunData>> runs;
  for (const fs::path& f : files) {
    RunSource source;
    source.run = f.string();
    source.cache = c.cache;
    runs.push_back(std::make_unique<RunData>(loadRunData(source)));
    const RunData& first = *runs.front();
    const RunData& last = *runs.back();
    const fs::path a = fs::weakly_canonical(first.resources->scene.file);
    const fs::path b = fs::weakly_canonical(last.resources->scene.file);
    if (a != b)
      throw augment::InputError(last.file, "is a run of scene " + b.string() + ", but " +
                                               first.file.string() + " is of scene " + a.string() +
                                               "; evaluate compares runs of one scene");
  }

  // The jobs: each original once (method none), then every augmentation.
  std::vector<Job> jobs;
  // Originals are keyed by example name: one recording per name in a batch.
  std::set<std::string> seen;
  for (const auto& run : runs) {
    const std::string key = run->run.example_name;
    if (seen.insert(key).second) {
      Job j{run.get(), &run->original, {}};
      j.score.method = "none";
      j.score.example = key;
      jobs.push_back(std::move(j));
    }
  }
  for (const auto& run : runs) {
    for (const augment::AugmentationResult& r : run->run.augmentations) {
      Job j{run.get(), &r.augmented, {}};
      j.score.method = methodOf(run->run.settings);
      j.score.run = run->file.string();
      j.score.example = run->run.example_name;
      j.score.index = r.index;
      j.score.accepted = r.accepted();
      j.score.used = r.accepted() || c.include_rejected;
      j.score.tangent = r.final.tangent();
      jobs.push_back(std::move(j));
    }
  }

  // Compute.
  const int threads = c.threads > 0
                          ? c.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  scoreAll(jobs, threads);
  std::vector<ScoredExample> scored;
  for (Job& j : jobs) scored.push_back(std::move(j.score));  // the ropes are not copied
  augment::SummaryOptions options;
  options.bounds = runs.front()->run.settings.transform_bounds;
  options.workspace = runs.front()->resources->scene.workspace;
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
  const augment::Scene& scene = runs.front()->resources->scene;
  const cv::Mat histogram = resimHistogramFigure(methods, scored);
  const cv::Mat map = topDownMapFigure(scene, methods, scored);

  // Write (the JSON table last: a complete evaluation.json means complete outputs).
  const fs::path dir = c.out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw augment::InputError(dir, "cannot create the output folder: " + ec.message());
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

namespace {

int runEvaluate(const EvaluateOptions& c) {
  std::fputs(evaluateRuns(c).c_str(), stdout);
  return 0;
}

}  // namespace

Runner setupEvaluate(CLI::App& sub) {
  auto c = std::make_shared<EvaluateOptions>();
  sub.add_option("runs", c->runs,
                 "Runs: augmentations.json files, run folders, or batch folders (all of one scene)")
      ->required();
  sub.add_option("--out", c->out, "Output folder")->required();
  sub.add_option("--seed", c->seed, "Seed of the bootstrap intervals (default 0)");
  sub.add_option("--bootstrap", c->bootstrap, "Bootstrap resamples per method (default 1000)");
  sub.add_option("--worst", c->worst, "Length of worst.txt (default 10)");
  sub.add_flag("--include-rejected", c->include_rejected,
               "Score every augmentation, not only accepted ones (the accepted column still "
               "counts accepted ones)");
  sub.add_option("-j", c->threads, "Threads (default 0: all cores)");
  sub.add_option("--cache", c->cache, "SDF cache folder (default: the user cache)");
  return [c] { return runEvaluate(*c); };
}

}  // namespace app
