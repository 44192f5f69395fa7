#include "pipeline/dataset.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "augment/augmentation_io.h"
#include "augment/json_reader.h"
#include "augment/seeds.h"
#include "augscope_version.h"
#include "core/input_error.h"
#include "pipeline/run_data.h"
#include "pipeline/shard.h"
#include "pipeline/staged_directory.h"

namespace pipeline {
namespace {

namespace fs = std::filesystem;

fs::path canonicalOrAbsolute(const fs::path& p) {
  std::error_code error;
  const fs::path c = fs::weakly_canonical(p, error);
  return error ? fs::absolute(p) : c;
}

Demo originalDemo(augment::Example example, const std::string& source) {
  Demo d;
  d.source = source;
  d.example_name = example.name;
  d.status = "original";
  d.example = std::move(example);
  return d;
}

Demo augmentationDemo(const augment::AugmentationRun& run, const augment::AugmentationResult& r,
                      const fs::path& run_file) {
  Demo d;
  d.example = r.augmented;
  d.source = run.source.string();
  d.example_name = run.example_name;
  d.run = run_file.string();
  d.augmentation_index = r.index;
  d.attempt = r.attempt;
  d.seed = r.seed;
  d.method = std::string(augment::methodName(r.method));
  d.solver = std::string(augment::solverKindName(run.settings.solver.kind));
  d.status = std::string(augment::statusName(r.status));
  d.reasons = r.accepted() ? std::vector<std::string>{} : r.reasons;
  d.transform = r.final.worldMatrix(run.centroid);
  d.tangent = r.final.tangent();
  for (int id = 0; id < augment::kObjectiveCount; ++id) {
    d.weighted_costs[std::string(augment::kObjectiveNames[id])] = r.final_costs[id].weighted;
  }
  d.weighted_costs["robot"] = r.robot_cost;
  if (r.check.resim_ran) d.resim_error = r.check.resim_error;
  return d;
}

}  // namespace

std::string demoName(int index) {
  return "demo_" + std::to_string(index);
}

Dataset datasetFromRuns(const std::vector<fs::path>& run_files, const DatasetOptions& options) {
  if (run_files.empty()) throw core::InputError("no runs given");
  Dataset dataset;
  fs::path scene_file;
  nlohmann::json runs = nlohmann::json::array();
  std::set<fs::path> sources_seen;
  for (const fs::path& given : run_files) {
    const fs::path file = runFile(given);
    const nlohmann::json root = augment::readJsonFile(file);
    const augment::AugmentationRun run = augment::augmentationsFromJson(root, file);
    const fs::path scene = canonicalOrAbsolute(runSceneFile(file, run));
    if (scene_file.empty()) {
      scene_file = scene;
    } else if (scene != scene_file) {
      throw core::InputError(file, "is a run of scene " + scene.string() + ", not of " +
                                       scene_file.string() + " like the runs before it");
    }
    runs.push_back({{"file", file.string()}, {"settings", root.at("settings")}});
    const fs::path source = canonicalOrAbsolute(runSourceFile(file, run));
    if (sources_seen.insert(source).second) {
      augment::Example original =
          augment::loadExample(source, static_cast<int>(run.layout.rope_points));
      original.scene = scene;
      dataset.demos.push_back(originalDemo(std::move(original), run.source.string()));
    }
    for (const augment::AugmentationResult& r : run.augmentations) {
      if (!r.accepted() && !options.include_rejected) continue;
      Demo d = augmentationDemo(run, r, file);
      d.example.scene = scene;
      dataset.demos.push_back(std::move(d));
    }
  }
  dataset.env_args = {{"scene", scene_file.string()},
                      {"scene_fingerprint", fileFingerprint(scene_file)},
                      {"augscope_version", AUGSCOPE_VERSION},
                      {"include_rejected", options.include_rejected},
                      {"split_seed", options.seed},
                      {"valid_fraction", options.valid_fraction},
                      {"runs", runs}};
  for (int i = 0; i < static_cast<int>(dataset.demos.size()); ++i) {
    dataset.masks[dataset.demos[i].status].push_back(i);
  }
  for (const char* key : {"original", "accepted", "rejected"}) dataset.masks[key];
  splitBySource(dataset, options.seed, options.valid_fraction);
  return dataset;
}

void splitBySource(Dataset& dataset, std::uint64_t seed, double valid_fraction) {
  if (!(valid_fraction >= 0 && valid_fraction < 1)) {
    throw core::InputError("--valid-fraction is " + std::to_string(valid_fraction) +
                           ", expected a number in [0, 1)");
  }
  // The example name is the group: stable across machines and across the paths runs use for it.
  std::vector<std::pair<std::uint64_t, std::string>> order;
  std::set<std::string> names;
  for (const Demo& d : dataset.demos) names.insert(d.example_name);
  for (const std::string& name : names) {
    order.emplace_back(augment::splitmix64(seed ^ augment::fnv1a64(name)), name);
  }
  std::sort(order.begin(), order.end());
  const int n = static_cast<int>(order.size());
  int valid = static_cast<int>(std::ceil(valid_fraction * n));
  if (n >= 2)
    valid = std::clamp(valid, 1, n - 1);
  else
    valid = 0;
  std::set<std::string> valid_names;
  for (int i = 0; i < valid; ++i) valid_names.insert(order[i].second);
  std::vector<int>& train = dataset.masks["train"];
  std::vector<int>& valid_demos = dataset.masks["valid"];
  train.clear();
  valid_demos.clear();
  for (int i = 0; i < static_cast<int>(dataset.demos.size()); ++i) {
    (valid_names.count(dataset.demos[i].example_name) ? valid_demos : train).push_back(i);
  }
}

void RecordingsWriter::write(const Dataset& dataset, const fs::path& out) const {
  StagedDirectory stage(out, "demo_0.json");
  for (int i = 0; i < static_cast<int>(dataset.demos.size()); ++i) {
    augment::Example example = dataset.demos[i].example;
    // Resolves from the final folder, where the file will be read.
    example.scene = canonicalOrAbsolute(example.scene)
                        .lexically_relative(canonicalOrAbsolute(out.empty() ? fs::path(".") : out));
    augment::saveExample(example, stage.path() / (demoName(i) + ".json"));
  }
  stage.commit();
}

}  // namespace pipeline
