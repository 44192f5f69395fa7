// `augscope export-gltf RUN [--aug N] [--step S | --all-steps] [--seconds-per-step 0.1]
//  [--objectives ...] [--no-robot ...] --out FILE.glb`: the scene, the robot, the rope and the
// arrows of one step, or of every step as an animation, as binary glTF for publication renders
// (viz/gltf_export.h: what is exported, the axes, how steps are animated).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/view_cli.h"
#include "core/input_error.h"
#include "pipeline/run_data.h"
#include "viz/gltf_export.h"
#include "viz/view_settings.h"

namespace cli {
namespace {

struct ExportGltfCommand {
  viz::ViewSettings view;
  std::string augmentation = "0";
  std::string step = "last";
  bool all_steps = false;
  double seconds_per_step = 0.1;
  std::string out;
};

int runExportGltf(const ExportGltfCommand& c, bool step_given) {
  // Parse and validate.
  if (std::filesystem::path(c.out).extension() != ".glb")
    throw core::InputError(c.out, "--out must be a .glb file (binary glTF)");
  if (c.all_steps && step_given)
    throw core::InputError("--step and --all-steps exclude each other");
  if (!(c.seconds_per_step >= 0.01 && c.seconds_per_step <= 60))
    throw core::InputError("--seconds-per-step must be in [0.01, 60]");
  const viz::ViewOptions view = viz::viewOptions(c.view, "off");
  const pipeline::RunData data = pipeline::loadRunData(c.view.source);
  const augment::AugmentationResult& aug = pipeline::augmentationNamed(data, c.augmentation);
  std::vector<int> steps;
  if (c.all_steps) {
    const int last = pipeline::resolveStep(aug, "last");  // throws for a run without a trace
    for (int s = 0; s <= last; ++s) steps.push_back(s);
  } else {
    steps.push_back(pipeline::resolveStep(aug, c.step));
  }

  // Compute and write.
  const viz::GltfSummary s = viz::exportGltf(data, aug, steps, view, c.seconds_per_step, c.out);
  std::printf(
      "export-gltf: augmentation %d, %zu step(s): %d nodes (%d animated), %d meshes, %d "
      "materials, %d triangles; wrote %s (%ju bytes)\n",
      aug.index, steps.size(), s.nodes, s.animated_nodes, s.meshes, s.materials, s.triangles,
      c.out.c_str(), std::uintmax_t(std::filesystem::file_size(c.out)));
  return 0;
}

}  // namespace

Runner setupExportGltf(CLI::App& sub) {
  auto c = std::make_shared<ExportGltfCommand>();
  addRunSourceOptions(sub, c->view.source);
  sub.add_option("--aug", c->augmentation,
                 "Augmentation: index, accepted or rejected (the first such; default 0)");
  auto* step = sub.add_option("--step", c->step,
                              "Step: index (negative from the end), first, middle, last or peak "
                              "(default last)");
  sub.add_flag("--all-steps", c->all_steps, "Every step, animated (one node per unchanged span)");
  sub.add_option("--seconds-per-step", c->seconds_per_step,
                 "Animation time per step with --all-steps (default 0.1)");
  addShownOptions(sub, c->view);
  sub.add_option("--out", c->out, "File to write (.glb)")->required();
  return [c, step] { return runExportGltf(*c, step->count() > 0); };
}

}  // namespace cli
