// `augscope batch DIR_OF_EXAMPLES --out DIR [-j threads] [the options of augment]`: augments every
// recording (*.json) in a folder into DIR/<example-name>/, with a progress bar on stderr. Work is
// split per augmentation over all cores by default; every augmentation's seed derives from
// (run seed, example name, index, attempt) only, so the results are identical for any -j.
// All examples and scenes are loaded and checked before anything is computed or written.
// Each example is written when its last augmentation is done; --resume skips finished ones.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include "cli/augment_options.h"
#include "cli/commands.h"
#include "core/input_error.h"
#include "pipeline/batch_resume.h"
#include "pipeline/parallel_for.h"
#include "pipeline/progress.h"
#include "pipeline/shard.h"

namespace cli {
namespace {

struct BatchCommand {
  std::string folder;
  int threads = 0;    // 0: all cores
  std::string shard;  // "I/N": only this shard of the recordings (shard.h)
  // --resume: skip examples already finished with the same settings (batch_resume.h).
  bool resume = false;
  pipeline::AugmentOptions options;
};

struct Job {
  std::filesystem::path file;
  std::shared_ptr<const pipeline::SceneResources> resources;
  std::unique_ptr<augment::AugmentationProblem> problem;
  augment::AugmentationRun run;
  int accepted = 0;
  bool finished_before = false;  // --resume: complete in the output folder already
};

int runBatch(const BatchCommand& c) {
  // Parse and validate everything first.
  const augment::AugmentSettings settings = pipeline::augmentSettings(c.options);
  if (c.threads < 0)
    throw core::InputError("-j must be ≥ 0 (0: all cores), got " + std::to_string(c.threads));
  const std::filesystem::path folder = c.folder;
  std::vector<std::filesystem::path> files = pipeline::recordingFiles(folder);
  const pipeline::Shard shard = pipeline::parseShard(c.shard);
  const std::vector<std::filesystem::path> all_files = files;
  if (shard.enabled) files = pipeline::shardFiles(all_files, shard);

  std::map<std::filesystem::path, std::shared_ptr<const pipeline::SceneResources>> scenes;
  std::vector<Job> jobs(files.size());
  std::set<std::string> names;
  for (size_t i = 0; i < files.size(); ++i) {
    Job& job = jobs[i];
    job.file = files[i];
    const std::filesystem::path scene_file =
        std::filesystem::absolute(pipeline::sceneFileFor(job.file, c.options.scene))
            .lexically_normal();
    auto& resources = scenes[scene_file];
    if (!resources)
      resources = pipeline::loadSceneResources(scene_file, c.options.cache, c.options.valid_model);
    job.resources = resources;
    augment::Example example = pipeline::loadExampleFor(job.file, *resources);
    if (example.name.find('/') != std::string::npos || example.name == "." ||
        example.name == "..") {
      throw core::InputError(job.file, "name '" + example.name + "' cannot be a folder name");
    }
    if (!names.insert(example.name).second) {
      throw core::InputError(job.file, "name '" + example.name + "' is used by another recording");
    }
    job.problem = std::make_unique<augment::AugmentationProblem>(
        pipeline::makeProblem(*resources, std::move(example), settings));
    job.run = pipeline::runHeader(job.file, *resources, *job.problem, settings);
    job.run.augmentations.resize(settings.count);
    if (c.resume) {
      const std::filesystem::path dir = std::filesystem::path(c.options.out) / job.run.example_name;
      if (const auto finished = pipeline::finishedExample(job.run, settings.count, dir)) {
        job.accepted = finished->accepted;
        job.finished_before = true;
      } else {
        pipeline::removeTemporaries(dir);
      }
    }
  }
  std::vector<size_t> todo;  // the jobs to compute
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (!jobs[i].finished_before) todo.push_back(i);
  }
  if (c.resume) {
    std::printf("batch --resume: %zu of %zu examples already complete\n", jobs.size() - todo.size(),
                jobs.size());
  }

  // Compute: one work item per (example, augmentation); items are independent and deterministic.
  // Each example is written as soon as its last augmentation is done, so a killed batch keeps
  // every finished example (and --resume skips them).
  const int total = static_cast<int>(todo.size()) * settings.count;
  const int threads = total > 0 ? pipeline::threadCount(c.threads, total) : 0;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return pipeline::secondsSince(start); };
  std::mutex jobs_mutex;  // guards done_per_job
  std::vector<int> done_per_job(jobs.size(), 0);
  pipeline::parallelFor(
      total, threads,
      [&](int item) {
        Job& job = jobs[todo[item / settings.count]];
        const int index = item % settings.count;
        job.run.augmentations[index] = augment::augmentOne(*job.problem, settings, index);
        bool job_done = false;
        {
          const std::lock_guard<std::mutex> lock(jobs_mutex);
          job_done = ++done_per_job[todo[item / settings.count]] == settings.count;
        }
        if (job_done) {
          double busy = 0;
          for (const augment::AugmentationResult& r : job.run.augmentations) busy += r.seconds;
          job.run.seconds = busy;  // per example: the sum of its augmentations' times
          augment::writeAugmentationOutputs(
              job.run, std::filesystem::path(c.options.out) / job.run.example_name);
          job.accepted = job.run.accepted();
        }
      },
      pipeline::progressBar("augmentations"));
  const double seconds = elapsed();

  // Write.
  const std::filesystem::path out = c.options.out;
  int accepted = 0;
  for (Job& job : jobs) {
    accepted += job.accepted;
    std::printf("%-32s accepted %3d/%d\n", job.run.example_name.c_str(), job.accepted,
                settings.count);
  }
  if (shard.enabled) {
    std::vector<std::string> names_written;
    for (const Job& job : jobs) names_written.push_back(job.run.example_name);
    std::vector<std::filesystem::path> scene_files;
    for (const auto& [file, resources] : scenes) scene_files.push_back(file);
    pipeline::writeShardManifest(out, pipeline::shardManifest(shard, folder, all_files, c.options,
                                                              names_written, scene_files));
    std::printf("shard %d/%d: %zu of %zu recordings\n", shard.index, shard.count, jobs.size(),
                all_files.size());
  }
  // Two rates: the whole batch's (wall time, writing included) and the augmentation work's alone
  // (the summed time of the augmentations, per thread), so a gap between them shows overhead.
  double work = 0;
  for (const size_t j : todo) work += jobs[j].run.seconds;
  std::printf(
      "batch: %zu examples, %d augmentations, accepted %d, %d threads, %.3f s: %.1f "
      "augmentations/s overall, %.1f augmentations/s per thread of augmentation work\n",
      jobs.size(), total, accepted, threads, seconds, seconds > 0 ? total / seconds : 0.0,
      work > 0 ? total / work : 0.0);
  return 0;
}

}  // namespace

Runner setupBatch(CLI::App& sub) {
  auto c = std::make_shared<BatchCommand>();
  sub.add_option("folder", c->folder, "Folder of recordings (*.json)")->required();
  sub.add_option("-j,--threads", c->threads, "Worker threads (default: all cores)");
  sub.add_flag("--resume", c->resume,
               "Continue a killed batch into the same --out: skip examples already finished with "
               "the same settings (an error if made with others)");
  sub.add_option("--shard", c->shard,
                 "Only shard I of N (1-based) of the recordings sorted by file name; merge the N "
                 "outputs with augscope merge");
  addAugmentOptions(sub, c->options);
  return [c] { return runBatch(*c); };
}

}  // namespace cli
