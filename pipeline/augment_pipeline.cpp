#include "pipeline/augment_pipeline.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>
#include <string_view>

#include "augment/example_checks.h"
#include "augment/json_reader.h"
#include "augment/mesh.h"
#include "core/input_error.h"

namespace pipeline {

augment::AugmentSettings augmentSettings(const AugmentOptions& o) {
  if (o.count <= 0) throw core::InputError("-n must be at least 1, got " + std::to_string(o.count));
  if (o.attempts <= 0) {
    throw core::InputError("--attempts must be at least 1, got " + std::to_string(o.attempts));
  }
  if (o.method != "optimize" && o.method != "gaussian") {
    throw core::InputError("--method is '" + o.method + "', expected optimize or gaussian");
  }
  if (o.out.empty()) throw core::InputError("--out is empty, expected an output folder");
  augment::AugmentSettings s;
  s.count = o.count;
  s.attempts = o.attempts;
  s.seed = o.seed;
  s.method = o.method == "gaussian" ? augment::Method::kGaussian : augment::Method::kOptimize;
  s.trace = !o.no_trace;
  s.trace_contributions = false;  // the files keep none; readers replay them (trace_replay.h)
  s.resimulate = !o.no_resim;
  if (!o.solver.empty()) {
    augment::SolverKind kind;
    if (!augment::parseSolverKind(o.solver, &kind)) {
      throw core::InputError("--solver is '" + o.solver + "', expected paper or contact");
    }
    s.solver = kind;
  }
  return s;
}

std::shared_ptr<const SceneResources> loadSceneResources(const std::filesystem::path& scene_file,
                                                         const std::string& cache,
                                                         const std::string& valid_model) {
  auto r = std::make_shared<SceneResources>();
  r->scene = augment::loadScene(scene_file);
  if (!valid_model.empty()) augment::setValidModel(r->scene, valid_model);
  // A mesh with holes has no inside by winding number; the SDF then takes its sign from a 3-ray
  // parity vote (sdf.h). Legal, but worth a warning: depths near the holes are guesses.
  for (const augment::EnvironmentMesh& m : r->scene.environment) {
    const augment::WatertightReport w = augment::checkWatertight(m.mesh);
    if (w.watertight()) continue;
    std::fprintf(stderr,
                 "augscope: warning: %s: mesh '%s' (%s) is not watertight (%d boundary, %d "
                 "non-manifold, %d misoriented edges); its SDF sign comes from a 3-ray parity "
                 "vote\n",
                 scene_file.filename().c_str(), m.name.c_str(), m.path.filename().c_str(),
                 w.boundary_edges, w.nonmanifold_edges, w.misoriented_edges);
  }
  r->sdf = augment::sceneSdf(
      r->scene, cache.empty() ? augment::defaultSdfCacheDir() : std::filesystem::path(cache),
      &r->sdf_stats);
  r->geometry = std::make_unique<augment::EnvironmentGeometry>(r->scene);
  if (!r->scene.robot.urdf.empty()) {
    r->robot.emplace(augment::RobotModel::load(r->scene.robot));
    r->robot_collision =
        std::make_unique<augment::RobotCollision>(*r->robot, *r->geometry, &r->sdf);
  }
  return r;
}

std::filesystem::path sceneFileFor(const std::filesystem::path& example_file,
                                   const std::string& scene_override) {
  if (!scene_override.empty()) return scene_override;
  const nlohmann::json doc = augment::readJsonFile(example_file);
  const augment::JsonReader root(doc, example_file);
  augment::Example only_scene;
  only_scene.scene = root.at("scene").string();
  return augment::scenePathOf(only_scene, example_file);
}

std::vector<std::filesystem::path> recordingFiles(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder)) {
    throw core::InputError(folder.string() + ": not a folder of recordings");
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw core::InputError(folder.string() + ": contains no *.json recordings");
  return files;
}

augment::Example loadExampleFor(const std::filesystem::path& example_file,
                                const SceneResources& resources) {
  augment::Example example = augment::loadExample(example_file, resources.scene.rope.points);
  if (resources.robot && !example.joint_names.empty()) {
    augment::checkJointNames(example, resources.robot->jointNames(), example_file);
  }
  augment::checkExampleFitsScene(example, resources.scene,
                                 resources.robot ? &*resources.robot : nullptr, example_file);
  if (example.name.empty()) throw core::InputError(example_file, "name is empty");
  return example;
}

augment::AugmentationProblem makeProblem(const SceneResources& resources, augment::Example example,
                                         const augment::AugmentSettings& settings) {
  augment::AugmentationProblem problem(resources.scene, resources.sdf,
                                       resources.robot ? &*resources.robot : nullptr,
                                       std::move(example));
  problem.enableExactChecks(*resources.geometry, resources.robot_collision.get());
  if (settings.resimulate) problem.enableResimulation();
  return problem;
}

augment::AugmentationRun runHeader(const std::filesystem::path& example_file,
                                   const SceneResources& resources,
                                   const augment::AugmentationProblem& problem,
                                   const augment::AugmentSettings& settings) {
  augment::AugmentationRun run;
  run.source = example_file;
  run.scene = resources.scene.file;
  run.example_name = problem.original.name;
  run.settings = augment::runSettings(resources.scene, settings);
  run.layout = problem.moved.layout;
  run.centroid = problem.moved.centroid;
  return run;
}

namespace {

// A cost column is as wide as its label, and at least as a number printed with %.2e.
int columnWidth(std::string_view label) {
  return std::max(9, static_cast<int>(label.size()));
}

}  // namespace

std::string summaryTable(const augment::AugmentationRun& run) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line,
                "%s: %zu augmentations, method %s, seed %llu, scene %s (final costs weighted)\n",
                run.example_name.c_str(), run.augmentations.size(),
                std::string(augment::methodName(run.settings.augment.method)).c_str(),
                static_cast<unsigned long long>(run.settings.augment.seed),
                run.scene.filename().string().c_str());
  out << line;
  // The final costs weighted (β L), as inspect and the figures show them: one column per
  // objective, as wide as its label.
  std::snprintf(line, sizeof line, "%5s %3s %-9s", "aug", "try", "status");
  out << line;
  for (const std::string_view label : augment::kObjectiveLabels) {
    std::snprintf(line, sizeof line, " %*s", columnWidth(label), std::string(label).c_str());
    out << line;
  }
  std::snprintf(line, sizeof line, " %9s %8s\n", "robot", "ms");
  out << line;
  std::map<std::string, int> reason_counts;
  for (const augment::AugmentationResult& r : run.augmentations) {
    std::snprintf(line, sizeof line, "%5d %3d %-9s", r.index, r.attempt,
                  std::string(augment::statusName(r.status)).c_str());
    out << line;
    for (int id = 0; id < augment::kObjectiveCount; ++id) {
      std::snprintf(line, sizeof line, " %*.2e", columnWidth(augment::kObjectiveLabels[id]),
                    r.final_costs[id].weighted);
      out << line;
    }
    std::snprintf(line, sizeof line, " %9.2e %8.3f\n", r.robot_cost, r.seconds * 1e3);
    out << line;
    if (!r.accepted()) {
      for (const std::string& reason : r.reasons) {
        reason_counts[reason.substr(0, reason.find(':'))]++;
      }
    }
  }
  for (const augment::AugmentationResult& r : run.augmentations) {
    if (!r.accepted()) out << "  " << r.describe(run.example_name) << "\n";
  }
  const int accepted = run.accepted();
  const int total = static_cast<int>(run.augmentations.size());
  std::snprintf(line, sizeof line, "accepted %d/%d, rejected %d", accepted, total,
                total - accepted);
  out << line;
  bool first = true;
  for (const auto& [what, n] : reason_counts) {
    out << (first ? " (" : ", ") << what << " " << n;
    first = false;
  }
  if (!first) out << ")";
  const double rate = run.seconds > 0 ? total / run.seconds : 0.0;
  std::snprintf(line, sizeof line, "; %.3f s, %.0f augmentations/s\n", run.seconds, rate);
  out << line;
  return out.str();
}

}  // namespace pipeline
