// `augscope evaluate RUN_DIR… --out DIR [--seed S] [--bootstrap N] [--worst N] [-j threads]
//  [--shard I/N]`:
// scores every augmentation of the given runs (augmentations.json, run folders or batch folders)
// and the original examples they came from for validity (re-simulation error), relevance (contacts
// kept, min-distance change, workspace) and diversity (transform spread and coverage, map
// coverage), as defined in augment/evaluation.h. One row per method: none (the originals),
// gaussian, paper and contact (the two solvers of optimize), each +learned with a learned validity
// model. Writes
//   DIR/evaluation.csv, DIR/evaluation.json  the comparison table (value, 95% interval, n)
//   DIR/examples.csv                         every scored example
//   DIR/resim_histogram.png                  re-simulation error per method
//   DIR/map.png                              where each method's ropes ended up, from above
//   DIR/worst.txt                            the worst scored augmentations, one "RUN --aug N"
//                                            per line: `augscope render $(sed -n 1p worst.txt)
//                                            --out w.png` or `augscope inspect … --aug N` opens one
// and prints the table (evaluation_report.h). All runs must be of one scene. Every file goes
// through a temporary name.
//
// With --shard I/N only shard I's runs are scored (every N-th of the run list, the runs of the
// arguments in order, each batch folder's sorted, starting at the I-th; with the originals of
// those runs), and DIR gets their scores (scores.json, evaluation_scores.h) and DIR/shard.json
// (kind "evaluate": seed, bootstrap, worst, include_rejected and the run list, which merge requires
// equal; shard.h) instead. `augscope merge` of shards 1..N summarizes the union in the unsharded
// order and writes the same bytes as one `evaluate` (mergeEvaluation below).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/seed_option.h"
#include "viz/evaluate_runs.h"

namespace cli {
namespace {

int runEvaluate(const viz::EvaluateOptions& c) {
  std::fputs(viz::evaluateRuns(c).c_str(), stdout);
  return 0;
}

}  // namespace

Runner setupEvaluate(CLI::App& sub) {
  auto c = std::make_shared<viz::EvaluateOptions>();
  sub.add_option("runs", c->runs,
                 "Runs: augmentations.json files, run folders, or batch folders (all of one scene)")
      ->required();
  sub.add_option("--out", c->out, "Output folder")->required();
  addSeedOption(sub, c->seed, "Seed of the bootstrap intervals (default 0)");
  sub.add_option("--bootstrap", c->bootstrap, "Bootstrap resamples per method (default 1000)");
  sub.add_option("--worst", c->worst, "Length of worst.txt (default 10)");
  sub.add_flag("--include-rejected", c->include_rejected,
               "Score every augmentation, not only accepted ones (the accepted column still "
               "counts accepted ones)");
  sub.add_option("-j", c->threads, "Threads (default 0: all cores)");
  sub.add_option("--cache", c->cache, "SDF cache folder (default: the user cache)");
  sub.add_option("--shard", c->shard,
                 "I/N: score only every N-th run starting at the I-th and write DIR/scores.json "
                 "and DIR/shard.json; `augscope merge` of shards 1..N writes the full evaluation");
  return [c] { return runEvaluate(*c); };
}

}  // namespace cli
