#include "viz/evaluate_runs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "augment/evaluation.h"
#include "augment/json_reader.h"
#include "core/input_error.h"
#include "pipeline/evaluation_scores.h"
#include "pipeline/parallel_for.h"
#include "pipeline/run_data.h"
#include "pipeline/shard.h"
#include "viz/evaluation_report.h"

namespace viz {
namespace {

namespace fs = std::filesystem;
using augment::ScoredExample;

std::string methodOf(const augment::RunSettings& s) {
  if (s.augment.method == augment::Method::kGaussian) return "gaussian";
  const std::string solver(augment::solverKindName(s.solver.kind));
  return s.valid.model.empty() ? solver : solver + "+learned";
}

// A job: score one example against its original.
struct Job {
  const pipeline::RunData* run;
  size_t run_index;                 // into the loaded runs
  const augment::Example* example;  // the original itself for "none"
  ScoredExample score;
};

void scoreAll(std::vector<Job>& jobs, int threads) {
  pipeline::parallelFor(static_cast<int>(jobs.size()), threads, [&](int i) {
    Job& j = jobs[i];
    const pipeline::SceneResources& r = *j.run->resources;
    j.score.resim = augment::resimulationError(r.sdf, augment::ropeSimSettings(r.scene),
                                               augment::heldIndices(r.scene), *j.example);
    j.score.relevance =
        augment::relevance(r.sdf, augment::relevanceRule(r.scene), j.run->original, *j.example);
    for (const augment::State& s : j.example->states) j.score.ropes.push_back(s.rope);
  });
}

}  // namespace

std::string evaluateRuns(const EvaluateOptions& c) {
  // Parse and validate.
  if (c.runs.empty()) throw core::InputError("evaluate needs at least one run");
  if (c.bootstrap < 0) throw core::InputError("--bootstrap must be ≥ 0");
  if (c.worst < 0) throw core::InputError("--worst must be ≥ 0");
  if (c.threads < 0) throw core::InputError("-j must be ≥ 0 (0: all cores)");
  const pipeline::Shard shard = pipeline::parseShard(c.shard);
  std::vector<fs::path> files;
  for (const std::string& given : c.runs)
    for (const fs::path& f : pipeline::runFilesIn(given)) files.push_back(f);
  std::vector<int> positions;  // of the runs to score, in `files`
  for (size_t i = static_cast<size_t>(shard.index - 1); i < files.size();
       i += static_cast<size_t>(shard.count))
    positions.push_back(static_cast<int>(i));
  std::vector<std::unique_ptr<pipeline::RunData>> runs;
  pipeline::SceneCache scenes;  // the runs are of one scene: loaded once
  for (const int position : positions) {
    pipeline::RunSource source;
    source.run = files[position].string();
    source.cache = c.cache;
    source.replay = false;  // scores need no trace
    runs.push_back(std::make_unique<pipeline::RunData>(pipeline::loadRunData(source, scenes)));
    const pipeline::RunData& first = *runs.front();
    const pipeline::RunData& last = *runs.back();
    const fs::path a = fs::weakly_canonical(first.resources->scene.file);
    const fs::path b = fs::weakly_canonical(last.resources->scene.file);
    if (a != b)
      throw core::InputError(last.file, "is a run of scene " + b.string() + ", but " +
                                            first.file.string() + " is of scene " + a.string() +
                                            "; evaluate compares runs of one scene");
  }

  // The jobs: each original once (method none), then every augmentation.
  std::vector<Job> jobs;
  // Originals are keyed by example name: one recording per name in a batch.
  std::set<std::string> seen;
  for (size_t i = 0; i < runs.size(); ++i) {
    const pipeline::RunData* run = runs[i].get();
    const std::string key = run->run.example_name;
    if (seen.insert(key).second) {
      Job j{run, i, &run->original, {}};
      j.score.method = "none";
      j.score.example = key;
      jobs.push_back(std::move(j));
    }
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    const pipeline::RunData* run = runs[i].get();
    for (const augment::AugmentationResult& r : run->run.augmentations) {
      Job j{run, i, &r.augmented, {}};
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
  scoreAll(jobs, c.threads);
  std::vector<ScoredExample> scored;
  for (Job& j : jobs) scored.push_back(std::move(j.score));  // the ropes are not copied
  if (!shard.enabled) {
    return writeEvaluation(scored, runs.front()->run.settings.transform_bounds,
                           runs.front()->resources->scene, c);
  }

  // A shard: its scores, losslessly, and the manifest merge checks (written last: a complete
  // shard.json means a complete shard).
  std::vector<pipeline::ScoredRun> scored_runs(runs.size());
  for (size_t i = 0; i < runs.size(); ++i) {
    scored_runs[i].position = positions[i];
    scored_runs[i].file = files[positions[i]].string();
    scored_runs[i].bounds = runs[i]->run.settings.transform_bounds;
  }
  for (size_t k = 0; k < jobs.size(); ++k) {
    pipeline::ScoredRun& run = scored_runs[jobs[k].run_index];
    if (scored[k].method == "none") {
      run.original = std::move(scored[k]);
    } else {
      run.augmentations.push_back(std::move(scored[k]));
    }
  }
  const fs::path dir = c.out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw core::InputError(dir, "cannot create the output folder: " + ec.message());
  augment::writeFileAtomically(dir / pipeline::kScoresFileName,
                               pipeline::scoresJson(scored_runs).dump() + "\n");
  nlohmann::json all = nlohmann::json::array();
  for (const fs::path& f : files) all.push_back(f.string());
  const nlohmann::json settings = {{"files", all},
                                   {"seed", c.seed},
                                   {"bootstrap", c.bootstrap},
                                   {"worst", c.worst},
                                   {"include_rejected", c.include_rejected}};
  std::vector<std::string> mine;
  for (const int position : positions) mine.push_back(files[position].string());
  std::vector<fs::path> scene_files;
  if (!runs.empty()) {
    scene_files.push_back(fs::absolute(runs.front()->resources->scene.file).lexically_normal());
  }
  pipeline::writeShardManifest(
      dir, pipeline::shardManifest("evaluate", shard, settings, mine, scene_files));
  std::ostringstream text;
  text << "evaluate: shard " << shard.index << "/" << shard.count << ": scored " << jobs.size()
       << " examples of " << runs.size() << " of " << files.size() << " runs -> "
       << (dir / pipeline::kScoresFileName).string()
       << " (combine the shards with augscope merge)\n";
  return text.str();
}

std::string mergeEvaluation(const std::vector<fs::path>& score_files,
                            const nlohmann::json& settings, const fs::path& scene_file,
                            const std::string& out) {
  // The settings, as `evaluate` had them (merge checked every shard has the same).
  EvaluateOptions c;
  c.out = out;
  const auto get = [&](const char* key) -> const nlohmann::json& {
    if (!settings.contains(key)) {
      throw core::InputError("merge: the evaluate shards' run has no " + std::string(key));
    }
    return settings.at(key);
  };
  try {
    c.seed = get("seed").get<std::uint64_t>();
    c.bootstrap = get("bootstrap").get<int>();
    c.worst = get("worst").get<int>();
    c.include_rejected = get("include_rejected").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(std::string("merge: the evaluate shards' settings: ") + e.what());
  }
  std::vector<std::string> files;
  for (const nlohmann::json& f : get("files"))
    files.push_back(f.is_string() ? f.get<std::string>() : "");

  // Every run exactly once, at its place in the run list.
  std::vector<pipeline::ScoredRun> runs;
  std::vector<const fs::path*> source_of;
  for (const fs::path& file : score_files) {
    for (pipeline::ScoredRun& run : pipeline::readScores(file)) {
      runs.push_back(std::move(run));
      source_of.push_back(&file);
    }
  }
  std::vector<const pipeline::ScoredRun*> ordered(files.size(), nullptr);
  for (size_t i = 0; i < runs.size(); ++i) {
    const pipeline::ScoredRun& run = runs[i];
    if (run.position < 0 || static_cast<size_t>(run.position) >= files.size() ||
        files[run.position] != run.file) {
      throw core::InputError(source_of[i]->string() + ": run " + run.file + " at position " +
                             std::to_string(run.position) + " is not in the shards' run list");
    }
    if (ordered[run.position]) {
      throw core::InputError(source_of[i]->string() + ": run " + run.file +
                             " is scored by two shards");
    }
    ordered[run.position] = &run;
  }
  for (size_t p = 0; p < files.size(); ++p) {
    if (!ordered[p]) throw core::InputError("merge: no shard scored run " + files[p]);
  }
  const augment::Scene scene = augment::loadScene(scene_file);

  // The unsharded order: each example's original once (from its first run), then every run's
  // augmentations.
  std::vector<ScoredExample> scored;
  std::set<std::string> seen;
  for (const pipeline::ScoredRun* run : ordered) {
    if (run->original && seen.insert(run->original->example).second) {
      scored.push_back(*run->original);
    }
  }
  for (const pipeline::ScoredRun* run : ordered)
    for (const ScoredExample& e : run->augmentations) scored.push_back(e);
  return writeEvaluation(scored, ordered.front()->bounds, scene, c);
}

}  // namespace viz
