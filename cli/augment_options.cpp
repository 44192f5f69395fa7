#include "cli/augment_options.h"

#include <CLI/CLI.hpp>

#include "cli/seed_option.h"

namespace cli {

void addAugmentOptions(CLI::App& sub, pipeline::AugmentOptions& o) {
  sub.add_option("--scene", o.scene, "Scene file (default: the scene the example names)");
  sub.add_option("-n,--count", o.count, "Augmentations per example (default 25)");
  addSeedOption(sub, o.seed, "Run seed; every augmentation's seed derives from it (default 0)");
  sub.add_option(
      "--attempts", o.attempts,
      "Draws per augmentation: rejected ones are redrawn up to this many times (default 1)");
  sub.add_option("--method", o.method, "optimize (the paper's method) or gaussian (the baseline)");
  sub.add_flag("--no-trace", o.no_trace, "Do not record the step-by-step trace (faster)");
  sub.add_option("--out", o.out, "Output folder")->required();
  sub.add_option("--cache", o.cache,
                 "SDF cache folder (default $AUGSCOPE_CACHE or ~/.cache/augscope)");
  sub.add_option("--solver", o.solver,
                 "Part-1 solver: contact (keeps contacts; the default) or paper (the paper's "
                 "projected gradient descent); default: the scene's solver.kind");
  sub.add_flag("--no-resim", o.no_resim,
               "Skip the re-simulation check (faster; accepted then means geometry only)");
  sub.add_option("--valid-model", o.valid_model,
                 "Learned validity model (augscope learn-valid) to use instead of the scene's "
                 "valid settings; its cost is max(valid.threshold, f(T))");
}

}  // namespace cli
