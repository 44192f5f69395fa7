// The work of `augscope evaluate` (cli/cmd_evaluate.cpp) as one call, shared by the command line
// and the Python module: scores the runs, writes every output into options.out and returns the text
// the command prints (the two tables and the worst list). Throws core::InputError for bad input.
// With options.shard it scores one shard and writes its scores instead; mergeEvaluation (used by
// `augscope merge`) turns the shards' scores into the full outputs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace viz {

struct EvaluateOptions {
  std::vector<std::string> runs;  // augmentations.json files, run folders or batch folders
  std::string out;
  std::uint64_t seed = 0;
  int bootstrap = 1000;
  int worst = 10;
  int threads = 0;  // 0: all cores
  std::string cache;
  // Score every augmentation, not only the accepted ones: what a dataset holds when the method's
  // acceptance check is not applied (the paper's Gaussian baseline has none).
  bool include_rejected = false;
  std::string shard;  // "I/N": score only that shard of the runs (empty: all)
};

std::string evaluateRuns(const EvaluateOptions& options);

// The outputs of one `evaluate` over all runs, from the scores.json of shards 1..N (in any order),
// whose shard.json `run` (seed, bootstrap, worst, include_rejected, files) merge has checked to be
// equal: that is `settings`. scene_file: the scene of the runs (the manifests' only scene). Reads
// and checks everything (core::InputError naming the file) before writing into `out`; returns the
// text evaluate prints.
std::string mergeEvaluation(const std::vector<std::filesystem::path>& score_files,
                            const nlohmann::json& settings, const std::filesystem::path& scene_file,
                            const std::string& out);

}  // namespace viz
