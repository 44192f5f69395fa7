// `augscope benefit --scene S [--originals 25,50,100,200] [--augmentations K]
//  [--methods none,gaussian,paper,contact] [--seeds 10] [--test 1000] [--pool P] [--seed S]
//  [--quick] [-j threads] --out DIR`: does augmentation help a learner? Trains the paper's
// is_close classifier with and without augmentation and scores it on held-out transitions
// (pipeline/benefit.h, docs/benefit.md). DIR (written whole, then renamed into place) holds
// benefit.json, benefit.csv, table.md, learning_curve.png and reproduce.sh; the numbers do not
// depend on -j.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "augment/json_reader.h"
#include "cli/commands.h"
#include "cli/seed_option.h"
#include "core/input_error.h"
#include "pipeline/benefit.h"
#include "pipeline/staged_directory.h"
#include "render/image_io.h"
#include "viz/benefit_figure.h"

namespace cli {
namespace {

struct BenefitCommand {
  pipeline::BenefitOptions options;
  std::string out;
  bool quick = false;
};

// A word for sh: single-quoted, its single quotes written as '\''.
std::string shellWord(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Every option spelled out, so the file reproduces the run whatever the defaults become.
std::string reproduceCommand(const pipeline::BenefitOptions& o, const std::string& out) {
  auto list = [](const auto& values) {
    std::string s;
    for (const auto& v : values) {
      if (!s.empty()) s += ",";
      if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::string>)
        s += v;
      else
        s += std::to_string(v);
    }
    return s;
  };
  return "augscope benefit --scene " + shellWord(o.scene.string()) + " --originals " +
         list(o.originals) + " --augmentations " + std::to_string(o.augmentations) + " --methods " +
         list(o.methods) + " --seeds " + std::to_string(o.seeds) + " --test " +
         std::to_string(o.test) + " --pool " + std::to_string(o.pool) + " --agreement " +
         std::to_string(o.agreement) + " --steps " + std::to_string(o.mlp.steps) + " --seed " +
         std::to_string(o.seed) + " --out " + shellWord(out);
}

int runBenefit(BenefitCommand& c) {
  // Parse and validate; --quick is the small run CI makes (explicit options still win).
  pipeline::BenefitOptions& o = c.options;
  if (c.out.empty()) throw core::InputError("--out is empty, expected a folder");
  pipeline::validateBenefitOptions(o);
  if (o.pool == 0) o.pool = 2 * *std::max_element(o.originals.begin(), o.originals.end());
  pipeline::StagedDirectory::checkReplaceable(c.out, "benefit.json");

  // Compute.
  const pipeline::BenefitResult result = pipeline::runBenefit(o);

  // Write.
  pipeline::StagedDirectory stage(c.out, "benefit.json");
  const std::string table = pipeline::benefitTable(result);
  augment::writeFileAtomically(stage.path() / "benefit.json",
                               pipeline::benefitJson(result).dump(2) + "\n");
  augment::writeFileAtomically(stage.path() / "benefit.csv", pipeline::benefitCsv(result));
  augment::writeFileAtomically(stage.path() / "table.md", table);
  augment::writeFileAtomically(stage.path() / "reproduce.sh",
                               "#!/bin/sh\n# Any -j gives the same numbers.\n" +
                                   reproduceCommand(result.options, c.out) + "\n");
  render::writePng(stage.path() / "learning_curve.png", viz::benefitFigure(result));
  stage.commit();
  std::printf(
      "benefit: %d pool and %d test transitions (%.0f%% and %.0f%% close), %ld failed "
      "draws; data %.1f s, augmentation %.1f s, training %.1f s\n",
      result.pool, result.test, 100 * result.pool_close_share, 100 * result.test_close_share,
      result.failed_draws, result.seconds_data, result.seconds_augment, result.seconds_train);
  std::printf("%s", table.c_str());
  std::printf("wrote %s\n", c.out.c_str());
  return 0;
}

}  // namespace

Runner setupBenefit(CLI::App& sub) {
  auto c = std::make_shared<BenefitCommand>();
  pipeline::BenefitOptions& o = c->options;
  sub.add_option("--scene", o.scene, "Scene file (its examples folder gives the start states)")
      ->required();
  auto* originals =
      sub.add_option("--originals", o.originals, "Training-set sizes N (default 25,50,100,200)")
          ->delimiter(',');
  auto* augmentations = sub.add_option("--augmentations", o.augmentations,
                                       "Augmentations K per original (default 25)");
  sub.add_option("--methods", o.methods, "Methods (default none,gaussian,paper,contact)")
      ->delimiter(',');
  auto* seeds = sub.add_option("--seeds", o.seeds, "Experiment seeds (default 10)");
  auto* test = sub.add_option("--test", o.test, "Held-out transitions (default 1000)");
  sub.add_option("--pool", o.pool, "Transitions to pick originals from (default 2 N)");
  sub.add_option("--agreement", o.agreement,
                 "Augmentations per original whose kept label is re-simulated (default 2)");
  sub.add_option("--steps", o.mlp.steps, "Adam steps per classifier (default 1500)");
  addSeedOption(sub, o.seed, "Run seed: the pool, the test set, the augmentations (default 0)");
  sub.add_flag("--quick", c->quick,
               "Small run (N 25,50, K 5, 3 seeds, 300 test) unless given explicitly");
  sub.add_option("-j,--threads", o.threads, "Worker threads (default: all cores)");
  sub.add_option("--cache", o.cache, "SDF cache folder");
  sub.add_option("--out", c->out, "Folder to write")->required();
  return [c, originals, augmentations, seeds, test] {
    if (c->quick) {
      pipeline::BenefitOptions& q = c->options;
      if (!originals->count()) q.originals = {25, 50};
      if (!augmentations->count()) q.augmentations = 5;
      if (!seeds->count()) q.seeds = 3;
      if (!test->count()) q.test = 300;
    }
    return runBenefit(*c);
  };
}

}  // namespace cli
