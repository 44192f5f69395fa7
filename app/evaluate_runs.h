// The work of `augscope evaluate` (cmd_evaluate.cpp) as one call, shared by the command line and
// the Python module: scores the runs, writes every output into options.out and returns the text the
// command prints (the two tables and the worst list). Throws InputError for bad input.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace app {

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
};

std::string evaluateRuns(const EvaluateOptions& options);

}  // namespace app
