#include "augment/scene.h"

#include <chrono>

#include "augment/input_error.h"
#include "augment/json_reader.h"
#include "augment/valid_model.h"

namespace augment {
namespace {

std::filesystem::path resolve(const std::filesystem::path& scene_file, const std::string& rel) {
  const std::filesystem::path p(rel);
  if (p.is_absolute()) return p;
  return (scene_file.parent_path() / p).lexically_normal();
}

void readBox(const JsonReader& box, Eigen::Vector3d& min, Eigen::Vector3d& max) {
  box.allowOnly({"min", "max"});
  min = box.at("min").vec3();
  max = box.at("max").vec3();
  for (int a = 0; a < 3; ++a) {
    if (!(min[a] <= max[a])) box.fail("has min > max on axis " + std::string(1, "xyz"[a]));
  }
}

EnvironmentMesh readEnvironmentMesh(const JsonReader& e) {
  e.allowOnly({"name", "mesh", "pose", "color"});
  EnvironmentMesh m;
  m.name = e.at("name").string();
  const JsonReader mesh = e.at("mesh");
  m.path = resolve(e.file(), mesh.string());
  if (e.has("pose")) m.X_WM = e.at("pose").pose();
  e.read("color", m.color);
  const auto start = std::chrono::steady_clock::now();
  try {
    m.mesh = transformed(loadMesh(m.path), m.X_WM);
  } catch (const InputError& error) {
    mesh.fail("(" + m.path.string() + "): " + error.what());
  }
  m.load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return m;
}

void readTransformBounds(const JsonReader& j, TransformBounds& b) {
  j.allowOnly({"translation_min", "translation_max", "rotation_min", "rotation_max"});
  j.read("translation_min", b.translation_min);
  j.read("translation_max", b.translation_max);
  j.read("rotation_min", b.rotation_min);
  j.read("rotation_max", b.rotation_max);
  for (int a = 0; a < 3; ++a) {
    if (b.translation_min[a] > b.translation_max[a])
      j.fail("has translation_min > translation_max");
    if (b.rotation_min[a] > b.rotation_max[a]) j.fail("has rotation_min > rotation_max");
  }
  if ((b.rotation_min.array().abs() > M_PI).any() || (b.rotation_max.array().abs() > M_PI).any())
    j.fail("has a rotation limit beyond pi radians");
}

void readWeights(const JsonReader& j, ObjectiveWeights& w) {
  j.allowOnly({"bbox", "valid", "occupancy", "delta_min_distance"});
  j.read("bbox", w.bbox);
  j.read("valid", w.valid);
  j.read("occupancy", w.occupancy);
  j.read("delta_min_distance", w.delta_min_distance);
  for (double v : {w.bbox, w.valid, w.occupancy, w.delta_min_distance})
    if (v < 0) j.fail("has a negative weight");
}

}  // namespace

std::string_view solverKindName(SolverKind kind) {
  return kind == SolverKind::kPaper ? "paper" : "contact";
}

bool parseSolverKind(std::string_view name, SolverKind* kind) {
  if (name == "paper") {
    *kind = SolverKind::kPaper;
  } else if (name == "contact") {
    *kind = SolverKind::kContact;
  } else {
    return false;
  }
  return true;
}

namespace {

void readSolver(const JsonReader& j, SolverSettings& s) {
  j.allowOnly({"kind", "outer_steps", "inner_steps", "inner_steps_last", "step_size", "step_decay",
               "inner_stop", "outer_stop", "gradient_clip_translation", "gradient_clip_rotation",
               "gaussian_sigma_position", "gaussian_sigma_joint"});
  if (j.has("kind")) {
    const std::string kind = j.at("kind").string();
    if (!parseSolverKind(kind, &s.kind))
      j.at("kind").fail("is '" + kind + "', expected paper or contact");
  }
  j.read("outer_steps", s.outer_steps);
  j.read("inner_steps", s.inner_steps);
  j.read("inner_steps_last", s.inner_steps_last);
  j.read("step_size", s.step_size);
  j.read("step_decay", s.step_decay);
  j.read("inner_stop", s.inner_stop);
  j.read("outer_stop", s.outer_stop);
  j.read("gradient_clip_translation", s.gradient_clip_translation);
  j.read("gradient_clip_rotation", s.gradient_clip_rotation);
  j.read("gaussian_sigma_position", s.gaussian_sigma_position);
  j.read("gaussian_sigma_joint", s.gaussian_sigma_joint);
  if (s.outer_steps < 1) j.at("outer_steps").fail("must be at least 1");
  if (s.inner_steps < 0 || s.inner_steps_last < 0) j.fail("has a negative inner step count");
  if (!(s.step_size > 0)) j.at("step_size").fail("must be positive");
  if (!(s.step_decay > 0 && s.step_decay <= 1)) j.at("step_decay").fail("must be in (0, 1]");
}

void readOccupancy(const JsonReader& j, OccupancySettings& o) {
  j.allowOnly({"contact_margin", "penetration_tolerance", "points_per_segment"});
  j.read("contact_margin", o.contact_margin);
  j.read("penetration_tolerance", o.penetration_tolerance);
  j.read("points_per_segment", o.points_per_segment);
  if (o.points_per_segment < 1) j.at("points_per_segment").fail("must be at least 1");
  if (o.contact_margin < 0 || o.penetration_tolerance < 0) j.fail("has a negative distance");
}

void readValid(const JsonReader& j, ValidSettings& v) {
  j.allowOnly({"max_tilt", "model", "threshold"});
  j.read("max_tilt", v.max_tilt);
  j.read("threshold", v.threshold);
  if (j.has("model")) v.model = resolve(j.file(), j.at("model").string());
  if (v.max_tilt < 0) j.at("max_tilt").fail("must not be negative");
}

void readAcceptance(const JsonReader& j, AcceptanceThresholds& a) {
  j.allowOnly({"max_occupancy_flips", "max_bbox_violation", "max_delta_min_distance",
               "max_ik_error", "max_tube_penetration", "max_resim_error"});
  j.read("max_occupancy_flips", a.max_occupancy_flips);
  j.read("max_bbox_violation", a.max_bbox_violation);
  j.read("max_delta_min_distance", a.max_delta_min_distance);
  j.read("max_ik_error", a.max_ik_error);
  j.read("max_tube_penetration", a.max_tube_penetration);
  j.read("max_resim_error", a.max_resim_error);
  if (a.max_tube_penetration < 0) j.at("max_tube_penetration").fail("must not be negative");
  if (!(a.max_resim_error > 0)) j.at("max_resim_error").fail("must be positive");
}

void readSdf(const JsonReader& j, SdfSettings& s) {
  j.allowOnly({"resolution", "min", "max"});
  if (j.has("resolution")) s.resolution = j.at("resolution").positive();
  j.read("min", s.min);
  j.read("max", s.max);
  for (int a = 0; a < 3; ++a)
    if (!(s.min[a] < s.max[a])) j.fail("has min >= max on axis " + std::string(1, "xyz"[a]));
  const Eigen::Vector3d cells = (s.max - s.min) / s.resolution;
  if (cells.prod() > 64e6) j.fail("asks for more than 64 million voxels");
}

void readRope(const JsonReader& j, RopeSpec& r) {
  j.allowOnly({"points", "length", "radius"});
  j.read("points", r.points);
  if (j.has("length")) r.length = j.at("length").positive();
  if (j.has("radius")) r.radius = j.at("radius").positive();
  if (r.points < 2) j.at("points").fail("must be at least 2");
}

void readFit(const JsonReader& j, FitThresholds& f) {
  j.allowOnly({"max_residual_mean", "max_residual_max", "min_coverage", "max_stretch"});
  if (j.has("max_residual_mean")) f.max_residual_mean = j.at("max_residual_mean").positive();
  if (j.has("max_residual_max")) f.max_residual_max = j.at("max_residual_max").positive();
  if (j.has("min_coverage")) f.min_coverage = j.at("min_coverage").number();
  if (j.has("max_stretch")) f.max_stretch = j.at("max_stretch").positive();
  if (!(f.min_coverage >= 0 && f.min_coverage <= 1)) j.at("min_coverage").fail("must be in [0, 1]");
}

void readRobot(const JsonReader& j, RobotSpec& r, int rope_points) {
  j.allowOnly({"urdf", "base_pose", "grippers", "collision_margin", "ik_attempts"});
  r.urdf = resolve(j.file(), j.at("urdf").string());
  if (j.has("base_pose")) r.X_WB = j.at("base_pose").pose();
  j.read("collision_margin", r.collision_margin);
  j.read("ik_attempts", r.ik_attempts);
  if (r.collision_margin < 0) j.at("collision_margin").fail("must not be negative");
  if (r.ik_attempts < 1) j.at("ik_attempts").fail("must be at least 1");
  const JsonReader grippers = j.at("grippers");
  if (grippers.size() != 2)
    grippers.fail("has " + std::to_string(grippers.size()) + " entries, expected 2 (left, right)");
  for (size_t i = 0; i < 2; ++i) {
    const JsonReader g = grippers[i];
    g.allowOnly({"link", "rope_index"});
    r.grippers[i].link = g.at("link").string();
    if (r.grippers[i].link.empty()) g.at("link").fail("is empty");
    const JsonReader index = g.at("rope_index");
    r.grippers[i].rope_index = index.integer();
    if (r.grippers[i].rope_index < 0 || r.grippers[i].rope_index >= rope_points)
      index.fail("is " + std::to_string(r.grippers[i].rope_index) + ", expected 0.." +
                 std::to_string(rope_points - 1));
  }
}

CameraPreset readCamera(const JsonReader& j) {
  j.allowOnly({"name", "eye", "target", "up", "fov_y_deg", "width", "height"});
  CameraPreset c;
  c.name = j.at("name").string();
  c.eye = j.at("eye").vec3();
  c.target = j.at("target").vec3();
  j.read("up", c.up);
  j.read("fov_y_deg", c.fov_y_deg);
  j.read("width", c.width);
  j.read("height", c.height);
  if (!(c.fov_y_deg > 1 && c.fov_y_deg < 179))
    j.at("fov_y_deg").fail("must be in (1, 179) degrees");
  if (c.width < 16 || c.height < 16 || c.width > 16384 || c.height > 16384)
    j.fail("has an image size outside 16..16384");
  if ((c.eye - c.target).norm() < 1e-6) j.fail("has eye == target");
  if ((c.eye - c.target).normalized().cross(c.up).norm() < 1e-6)
    j.fail("has up parallel to the view direction");
  return c;
}

void readColors(const JsonReader& j, SceneColors& c) {
  j.allowOnly({"background", "rope_first", "rope_last", "gripper", "robot"});
  j.read("background", c.background);
  j.read("rope_first", c.rope_first);
  j.read("rope_last", c.rope_last);
  j.read("gripper", c.gripper);
  j.read("robot", c.robot);
}

}  // namespace

const CameraPreset* Scene::camera(const std::string& camera_name) const {
  for (const CameraPreset& c : cameras)
    if (c.name == camera_name) return &c;
  return nullptr;
}

std::vector<const TriangleMesh*> Scene::meshes() const {
  std::vector<const TriangleMesh*> out;
  for (const EnvironmentMesh& e : environment) out.push_back(&e.mesh);
  return out;
}

Scene loadScene(const std::filesystem::path& path) {
  const nlohmann::json doc = readJsonFile(path);
  const JsonReader root(doc, path);
  root.allowOnly({"name", "environment", "workspace", "transform_bounds", "weights", "solver",
                  "occupancy", "valid", "acceptance", "sdf", "rope", "robot", "cameras", "colors",
                  "examples", "fit"});
  Scene scene;
  scene.file = path;
  scene.name = root.at("name").string();
  if (root.has("rope")) readRope(root.at("rope"), scene.rope);

  const JsonReader environment = root.at("environment");
  if (environment.size() == 0) environment.fail("is empty, expected at least one mesh");
  for (size_t i = 0; i < environment.size(); ++i) {
    scene.environment.push_back(readEnvironmentMesh(environment[i]));
    for (size_t k = 0; k + 1 < scene.environment.size(); ++k)
      if (scene.environment[k].name == scene.environment.back().name)
        environment[i].at("name").fail("\"" + scene.environment.back().name + "\" is used twice");
  }
  readBox(root.at("workspace"), scene.workspace.min, scene.workspace.max);
  if (root.has("transform_bounds"))
    readTransformBounds(root.at("transform_bounds"), scene.transform_bounds);
  if (root.has("weights")) readWeights(root.at("weights"), scene.weights);
  if (root.has("solver")) readSolver(root.at("solver"), scene.solver);
  if (root.has("occupancy")) readOccupancy(root.at("occupancy"), scene.occupancy);
  if (root.has("valid")) readValid(root.at("valid"), scene.valid);
  if (!scene.valid.model.empty()) setValidModel(scene, scene.valid.model);
  if (root.has("acceptance")) readAcceptance(root.at("acceptance"), scene.acceptance);
  if (root.has("sdf")) readSdf(root.at("sdf"), scene.sdf);
  if (root.has("fit")) readFit(root.at("fit"), scene.fit);
  readRobot(root.at("robot"), scene.robot, scene.rope.points);
  if (root.has("cameras")) {
    const JsonReader cameras = root.at("cameras");
    for (size_t i = 0; i < cameras.size(); ++i) {
      scene.cameras.push_back(readCamera(cameras[i]));
      for (size_t k = 0; k + 1 < scene.cameras.size(); ++k)
        if (scene.cameras[k].name == scene.cameras.back().name)
          cameras[i].at("name").fail("\"" + scene.cameras.back().name + "\" is used twice");
    }
  }
  if (root.has("colors")) readColors(root.at("colors"), scene.colors);
  if (root.has("examples")) scene.examples_dir = resolve(path, root.at("examples").string());
  return scene;
}

void setValidModel(Scene& scene, const std::filesystem::path& model_file) {
  scene.valid.model = model_file;
  scene.valid.learned = std::make_shared<const ValidModel>(loadValidModel(model_file));
}

}  // namespace augment
