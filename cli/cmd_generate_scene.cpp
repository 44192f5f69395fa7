// `augscope generate-scene --seed N --out DIR [--count K] [--robot URDF] [--cache C]`: writes a
// random engine-bay scene decided by the seed (augment/scene_generator.h) and its recordings:
// DIR/scene.json, DIR/layout.json (the drawn numbers), DIR/meshes/*.obj, DIR/robot/ (a copy of the
// robot, so the folder is self-contained and its bytes do not depend on where it is),
// DIR/scripts/*.json and DIR/examples/*.json, each script simulated as `augscope simulate` does
// (pipeline/recording_simulation.h). A script the simulator rejects is redrawn (derived seeds) up
// to kDraws times, then dropped with one warning line; the scene fails (exit 2) when fewer than
// kMinRecordings survive. Everything is written into a staged folder renamed into place at the end.
// With --count K the scenes of seeds N .. N+K-1 go to DIR/scene_<seed>/.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "augment/example.h"
#include "augment/generated_scripts.h"
#include "augment/json_reader.h"
#include "augment/robot.h"
#include "augment/scene_generator.h"
#include "augscope_version.h"
#include "cli/commands.h"
#include "core/input_error.h"
#include "pipeline/recording_simulation.h"
#include "pipeline/staged_directory.h"

namespace cli {
namespace {

namespace fs = std::filesystem;

constexpr int kDraws = 4;          // the scene's own draw and up to 3 redraws per script
constexpr int kMinRecordings = 4;  // fewer surviving recordings fail the scene
constexpr const char* kSceneRef = "../scene.json";  // the scene seen from scripts/ and examples/

struct GenerateSceneOptions {
  std::int64_t seed = -1;
  std::string out;
  std::optional<int> count;
  std::string robot = std::string(AUGSCOPE_SOURCE_DIR) + "/assets/robot/bimanual.urdf";
  std::string cache;  // empty: no SDF cache (every generated scene is new)
};

std::string readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in.is_open()) throw core::InputError(file, "cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw core::InputError(file, "cannot read");
  return text.str();
}

// The robot's files (the URDF and the meshes it names) by path relative to the robot folder; the
// URDF is renamed to the scene's robot/bimanual.urdf.
using RobotFiles = std::vector<std::pair<fs::path, std::string>>;

RobotFiles readRobotFiles(const fs::path& urdf) {
  augment::RobotSpec spec;
  spec.urdf = fs::absolute(urdf).lexically_normal();
  spec.grippers = {augment::Gripper{"left_tool", 0}, augment::Gripper{"right_tool", 24}};
  const augment::RobotModel robot = augment::RobotModel::load(spec);
  const fs::path folder = spec.urdf.parent_path();
  RobotFiles files = {{fs::path(augment::kGeneratedRobotUrdf).filename(), readBytes(spec.urdf)}};
  for (const auto& [geometry, pose] : robot.visuals(robot.homeJoints())) {
    if (geometry.mesh.empty()) continue;
    const fs::path rel = geometry.mesh.lexically_normal().lexically_relative(folder);
    if (rel.empty() || *rel.begin() == "..") {
      throw core::InputError(urdf, "mesh " + geometry.mesh.string() +
                                       " is outside the URDF's folder; cannot copy the robot");
    }
    bool seen = false;
    for (const auto& f : files) seen = seen || f.first == rel;
    if (!seen) files.emplace_back(rel, readBytes(geometry.mesh));
  }
  return files;
}

void makeFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw core::InputError(dir.string() + ": cannot create the folder: " + ec.message());
}

// Writes the scene's files that need no simulation: scene.json, layout.json, meshes, robot.
void writeSceneFiles(const augment::GeneratedScene& g, const RobotFiles& robot,
                     const fs::path& dir) {
  makeFolder(dir / "meshes");
  for (const augment::BayPart& part : g.parts) {
    augment::saveObj(part.mesh, dir / augment::generatedMeshPath(part.name));
  }
  const fs::path robot_dir = dir / fs::path(augment::kGeneratedRobotUrdf).parent_path();
  for (const auto& [rel, bytes] : robot) {
    makeFolder((robot_dir / rel).parent_path());
    augment::writeFileAtomically(robot_dir / rel, bytes);
  }
  augment::writeFileAtomically(dir / "layout.json",
                               augment::jsonFileText(augment::layoutJson(g.layout, g.seed)));
  augment::writeFileAtomically(dir / "scene.json", augment::jsonFileText(g.scene));
}

struct Recorded {
  augment::RecordingScript script;
  augment::Example example;
};

// The recording of script `name`: the scene's own draw (draw 0, as in g.scripts) or, when the
// generator or the simulator rejects it, a redraw with a derived seed, kDraws draws in all. Prints
// one line per recording and per rejected draw; empty, with the last reason, when all fail.
std::optional<Recorded> recordScript(const augment::GeneratedScene& g,
                                     const pipeline::SimulationContext& context,
                                     const std::string& name, std::string* reason) {
  for (int draw = 0; draw < kDraws; ++draw) {
    std::string problem;
    const std::optional<augment::RecordingScript> script =
        augment::generateScript(g.layout, g.parts, g.seed, name, draw, &problem);
    if (!script) {
      *reason = "no draw passes the generator's checks (last: " + problem + ")";
    } else {
      try {
        const std::string note = draw > 0 ? "  (draw " + std::to_string(draw) + ")" : "";
        augment::Example example =
            pipeline::simulateScript(context, *script, kSceneRef, /*print_states=*/false, note);
        return Recorded{*script, std::move(example)};
      } catch (const core::InputError& e) {
        *reason = e.what();  // rejected by the simulator
      }
    }
    std::printf("%-28s draw %d rejected: %s\n", name.c_str(), draw, reason->c_str());
  }
  return std::nullopt;
}

// Generates, simulates and writes one scene into `final_dir`; returns false (after one error line)
// when too few recordings survive.
bool generateOne(std::uint64_t seed, const fs::path& final_dir, const RobotFiles& robot,
                 const fs::path& cache) {
  const auto start = std::chrono::steady_clock::now();
  pipeline::StagedDirectory stage(final_dir, "scene.json");
  const augment::GeneratedScene g = augment::generateScene(seed);
  writeSceneFiles(g, robot, stage.path());
  const pipeline::SimulationContext context =
      pipeline::loadSimulationContext(stage.path() / "scene.json", cache);
  makeFolder(stage.path() / "scripts");
  makeFolder(stage.path() / "examples");

  std::printf("%s (seed %llu): %zu parts\n", stage.finalPath().filename().c_str(),
              static_cast<unsigned long long>(seed), g.parts.size());
  const std::vector<std::string>& names = augment::generatedScriptNames();
  int survived = 0;
  for (const std::string& name : names) {
    std::string reason;
    const std::optional<Recorded> r = recordScript(g, context, name, &reason);
    if (!r) {
      std::fprintf(stderr, "augscope: warning: seed %llu: dropped %s after %d draws: %s\n",
                   static_cast<unsigned long long>(seed), name.c_str(), kDraws, reason.c_str());
      continue;
    }
    augment::writeFileAtomically(stage.path() / "scripts" / (name + ".json"),
                                 augment::jsonFileText(augment::scriptJson(r->script, kSceneRef)));
    augment::saveExample(r->example, stage.path() / "examples" / (name + ".json"));
    ++survived;
  }
  if (survived < kMinRecordings) {
    std::fprintf(stderr,
                 "augscope: error: seed %llu: only %d of %zu recordings survived simulation "
                 "(need %d); nothing written to %s\n",
                 static_cast<unsigned long long>(seed), survived, names.size(), kMinRecordings,
                 stage.finalPath().c_str());
    return false;
  }
  stage.commit();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("wrote %d of %zu recordings to %s in %.2f s\n", survived, names.size(),
              stage.finalPath().c_str(), seconds);
  return true;
}

int runGenerateScene(const GenerateSceneOptions& o) {
  // Validate everything before any work.
  if (o.seed < 0) throw core::InputError("--seed must be >= 0, got " + std::to_string(o.seed));
  if (o.count && *o.count < 1) {
    throw core::InputError("--count must be at least 1, got " + std::to_string(*o.count));
  }
  if (o.out.empty()) throw core::InputError("--out is empty, expected a folder");
  const int count = o.count.value_or(1);
  std::vector<std::pair<std::uint64_t, fs::path>> scenes;
  for (int i = 0; i < count; ++i) {
    const std::uint64_t seed = static_cast<std::uint64_t>(o.seed) + static_cast<std::uint64_t>(i);
    const fs::path dir =
        o.count ? fs::path(o.out) / ("scene_" + std::to_string(seed)) : fs::path(o.out);
    pipeline::StagedDirectory::checkReplaceable(dir, "scene.json");
    scenes.emplace_back(seed, dir);
  }
  const RobotFiles robot = readRobotFiles(o.robot);

  int failed = 0;
  for (const auto& [seed, dir] : scenes) failed += generateOne(seed, dir, robot, o.cache) ? 0 : 1;
  return failed == 0 ? 0 : 2;
}

}  // namespace

Runner setupGenerateScene(CLI::App& sub) {
  auto o = std::make_shared<GenerateSceneOptions>();
  sub.add_option("--seed", o->seed, "Seed that decides the scene and its scripts (>= 0)")
      ->required();
  sub.add_option("--out", o->out, "Scene folder (with --count: folder of scene_<seed>/ folders)")
      ->required();
  sub.add_option("--count", o->count, "Write K scenes, seeds N .. N+K-1, to DIR/scene_<seed>/");
  sub.add_option("--robot", o->robot, "URDF to copy into the scene (as robot/bimanual.urdf)")
      ->capture_default_str();
  sub.add_option("--cache", o->cache, "SDF cache folder (default: none)");
  return [o]() { return runGenerateScene(*o); };
}

}  // namespace cli
