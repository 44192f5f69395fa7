#include "pipeline/recording_simulation.h"

#include <cstdio>

#include "augment/rope_sim.h"

namespace pipeline {

SimulationContext loadSimulationContext(const std::filesystem::path& scene_file,
                                        const std::filesystem::path& cache) {
  SimulationContext context;
  context.scene = augment::loadScene(scene_file);
  context.sdf = augment::sceneSdf(context.scene, cache);
  context.robot =
      std::make_unique<augment::RobotModel>(augment::RobotModel::load(context.scene.robot));
  context.geometry = std::make_unique<augment::EnvironmentGeometry>(context.scene);
  context.collision = std::make_unique<augment::RobotCollision>(*context.robot, *context.geometry);
  return context;
}

augment::Example simulateScript(const SimulationContext& context,
                                const augment::RecordingScript& script,
                                const std::string& scene_ref, bool print_states,
                                const std::string& note) {
  augment::RecordingReport report;
  augment::Example example = augment::simulateRecording(
      script, context.scene, context.sdf, *context.robot, augment::ropeSimSettings(context.scene),
      scene_ref, augment::RecordingLimits{}, &report, context.collision.get());
  std::printf("%-28s %-13s %zu states  %6.1f ms%s\n", script.name.c_str(), script.category.c_str(),
              report.states.size(), report.seconds * 1e3, note.c_str());
  if (!print_states) return example;
  for (size_t s = 0; s < report.states.size(); ++s) {
    const augment::RecordedStateReport& r = report.states[s];
    std::printf("    state %zu: min SDF %+.4f m, %2d contacts, strain %.4f, %s, IK %.1e/%.1e m\n",
                s, r.sim.stats.min_sdf, r.sim.stats.contacts, r.sim.stats.max_strain,
                r.sim.settled ? "settled" : "time limit", r.ik_error[0], r.ik_error[1]);
  }
  return example;
}

}  // namespace pipeline
