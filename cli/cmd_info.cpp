// `augscope info SCENE.json`: what a scene loads — meshes with triangle counts, bounds and
// watertightness, the robot's joints and limits, the recordings found, the SDF, and load timings.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "augment/example.h"
#include "augment/example_checks.h"
#include "augment/json_reader.h"
#include "augment/robot.h"
#include "augment/scene.h"
#include "augment/scene_fields.h"
#include "augment/sdf.h"
#include "cli/commands.h"
#include "core/input_error.h"
#include "pipeline/progress.h"

namespace cli {
namespace {

struct InfoOptions {
  std::string scene;
  std::string out;
  std::string cache;
  bool no_sdf = false;
};

std::string vec(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return buf;
}

// Paths in a scene resolve relative to the scene file. Ones outside its project folder (the
// folder that holds the scene's folder, so the bundled scenes/ and assets/ side by side are
// inside) are allowed, but noted: copying the project would not take them along. Symbolic links
// are followed, so a link cannot hide where a file really is.
std::string outsideNote(const std::filesystem::path& scene_file, const std::filesystem::path& p) {
  std::error_code ec;
  const auto root = std::filesystem::weakly_canonical(
      std::filesystem::absolute(scene_file).parent_path().parent_path(), ec);
  const auto rel =
      std::filesystem::weakly_canonical(std::filesystem::absolute(p), ec).lexically_relative(root);
  return (rel.empty() || *rel.begin() == "..")
             ? "  [outside the project folder " + root.string() + "]"
             : "";
}

int runInfo(const InfoOptions& o) {
  std::ostringstream r;
  auto line = [&r](const std::string& s) { r << s << "\n"; };
  char buf[512];

  auto start = std::chrono::steady_clock::now();
  const augment::Scene scene = augment::loadScene(o.scene);
  const double scene_seconds = pipeline::secondsSince(start);
  line("scene " + scene.name + " (" + scene.file.string() + ")");
  std::snprintf(buf, sizeof buf, "  loaded in %.1f ms", scene_seconds * 1e3);
  line(buf);

  line("environment: " + std::to_string(scene.environment.size()) + " meshes");
  size_t total_triangles = 0;
  for (const augment::EnvironmentMesh& m : scene.environment) {
    const augment::WatertightReport w = augment::checkWatertight(m.mesh);
    const augment::Aabb b = augment::bounds(m.mesh);
    total_triangles += m.mesh.triangles.size();
    std::snprintf(
        buf, sizeof buf, "  %-12s %6zu triangles %6zu vertices  bounds %s..%s  %s  %.1f ms",
        m.name.c_str(), m.mesh.triangles.size(), m.mesh.vertices.size(), vec(b.min).c_str(),
        vec(b.max).c_str(),
        w.watertight() ? "watertight"
                       : ("NOT watertight (" + std::to_string(w.boundary_edges) + " boundary, " +
                          std::to_string(w.nonmanifold_edges) + " non-manifold edges)")
                             .c_str(),
        m.load_seconds * 1e3);
    line(buf + outsideNote(scene.file, m.path));
  }
  line("  total " + std::to_string(total_triangles) + " triangles");
  line("workspace " + vec(scene.workspace.min) + ".." + vec(scene.workspace.max));
  line("transform bounds: translation " + vec(scene.transform_bounds.translation_min) + ".." +
       vec(scene.transform_bounds.translation_max) + " m, rotation " +
       vec(scene.transform_bounds.rotation_min) + ".." + vec(scene.transform_bounds.rotation_max) +
       " rad");
  std::string weights = "weights:";
  for (const std::string& name : augment::weightNames()) {
    std::snprintf(buf, sizeof buf, "%s %s %.3g", weights.back() == ':' ? "" : ",", name.c_str(),
                  scene.weights[augment::objectiveId(name)]);
    weights += buf;
  }
  line(weights);

  start = std::chrono::steady_clock::now();
  const augment::RobotModel robot = augment::RobotModel::load(scene.robot);
  const double robot_seconds = pipeline::secondsSince(start);
  std::snprintf(buf, sizeof buf,
                "robot %s: %zu joints, tools %s (rope point %d), %s (rope point %d), %.1f ms",
                scene.robot.urdf.filename().c_str(), robot.joints().size(),
                scene.robot.grippers[0].link.c_str(), scene.robot.grippers[0].rope_index,
                scene.robot.grippers[1].link.c_str(), scene.robot.grippers[1].rope_index,
                robot_seconds * 1e3);
  line(buf + outsideNote(scene.file, scene.robot.urdf));
  for (const augment::JointInfo& j : robot.joints()) {
    std::snprintf(buf, sizeof buf, "  %-16s [%7.3f, %7.3f] rad", j.name.c_str(), j.lower, j.upper);
    line(buf);
  }

  if (!o.no_sdf) {
    augment::SdfBuildStats stats;
    const std::filesystem::path cache =
        o.cache.empty() ? augment::defaultSdfCacheDir() : std::filesystem::path(o.cache);
    const augment::SignedDistanceField sdf = augment::sceneSdf(scene, cache, &stats);
    std::snprintf(buf, sizeof buf, "sdf: %d x %d x %d voxels at %.3f m, %s in %.1f ms (%s)",
                  sdf.dims.x(), sdf.dims.y(), sdf.dims.z(), sdf.resolution,
                  stats.from_cache ? "loaded from cache" : "built", stats.seconds * 1e3,
                  stats.cache_file.string().c_str());
    line(buf);
  }

  line("cameras: " + std::to_string(scene.cameras.size()));
  for (const augment::CameraPreset& c : scene.cameras) {
    std::snprintf(buf, sizeof buf, "  %-10s eye %s target %s fov %.0f deg %dx%d", c.name.c_str(),
                  vec(c.eye).c_str(), vec(c.target).c_str(), c.fov_y_deg, c.width, c.height);
    line(buf);
  }

  if (!scene.examples_dir.empty() && std::filesystem::is_directory(scene.examples_dir)) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(scene.examples_dir))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    line("examples in " + scene.examples_dir.string() + ": " + std::to_string(files.size()) +
         outsideNote(scene.file, scene.examples_dir));
    const auto names = robot.jointNames();
    for (const auto& f : files) {
      start = std::chrono::steady_clock::now();
      const augment::Example ex = augment::loadExample(f, scene.rope.points);
      augment::checkJointNames(ex, names, f);
      augment::checkExampleFitsScene(ex, scene, &robot, f);
      std::snprintf(buf, sizeof buf, "  %-28s %zu states  %.1f ms", f.filename().c_str(),
                    ex.states.size(), pipeline::secondsSince(start) * 1e3);
      std::string label;
      if (ex.label.is_object() && ex.label.contains("category")) {
        label = "  category " + ex.label["category"].dump();
      } else if (!ex.label.is_null()) {
        label = "  label " + ex.label.dump().substr(0, 60);
      }
      line(buf + label);
    }
  }

  std::fputs(r.str().c_str(), stdout);
  if (!o.out.empty()) {
    const std::filesystem::path out(o.out);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    augment::writeFileAtomically(out, r.str());
  }
  return 0;
}

}  // namespace

Runner setupInfo(CLI::App& sub) {
  auto o = std::make_shared<InfoOptions>();
  sub.add_option("scene", o->scene, "Scene file (scenes/*.json)")->required();
  sub.add_option("--out", o->out, "Also write the report to this file");
  sub.add_option("--cache", o->cache,
                 "SDF cache folder (default $AUGSCOPE_CACHE or ~/.cache/augscope)");
  sub.add_flag("--no-sdf", o->no_sdf, "Skip building/loading the SDF");
  return [o] { return runInfo(*o); };
}

}  // namespace cli
