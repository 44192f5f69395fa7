#include "augment/scene.h"

#include <chrono>

#include "augment/json_reader.h"
#include "augment/scene_fields.h"
#include "augment/valid_model.h"
#include "core/input_error.h"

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
  } catch (const core::InputError& error) {
    mesh.fail("(" + m.path.string() + "): " + error.what());
  }
  m.load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return m;
}

// A key that must be positive when given (every default is): JsonReader::positive's check.
void requirePositive(const JsonReader& j, const char* key) {
  if (j.has(key)) j.at(key).positive();
}

void readTransformBounds(const JsonReader& j, TransformBounds& b) {
  readFields(j, b, transformBoundsFields());
  for (int a = 0; a < 3; ++a) {
    if (b.translation_min[a] > b.translation_max[a])
      j.fail("has translation_min > translation_max");
    if (b.rotation_min[a] > b.rotation_max[a]) j.fail("has rotation_min > rotation_max");
  }
  if ((b.rotation_min.array().abs() > M_PI).any() || (b.rotation_max.array().abs() > M_PI).any())
    j.fail("has a rotation limit beyond pi radians");
}

void readWeights(const JsonReader& j, ObjectiveWeights& w) {
  const std::vector<std::string> names = weightNames();
  j.allowOnly(names);
  for (const std::string& name : names) j.read(name, w[objectiveId(name)]);
  for (double v : w)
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
  readFields(j, s, solverFields(), {"kind"});
  if (j.has("kind")) {
    const std::string kind = j.at("kind").string();
    if (!parseSolverKind(kind, &s.kind))
      j.at("kind").fail("is '" + kind + "', expected paper or contact");
  }
  if (s.outer_steps < 1) j.at("outer_steps").fail("must be at least 1");
  if (s.inner_steps < 0 || s.inner_steps_last < 0) j.fail("has a negative inner step count");
  if (!(s.step_size > 0)) j.at("step_size").fail("must be positive");
  if (!(s.step_decay > 0 && s.step_decay <= 1)) j.at("step_decay").fail("must be in (0, 1]");
}

void readOccupancy(const JsonReader& j, OccupancySettings& o) {
  readFields(j, o, occupancyFields());
  if (o.points_per_segment < 1) j.at("points_per_segment").fail("must be at least 1");
  if (o.contact_margin < 0 || o.penetration_tolerance < 0) j.fail("has a negative distance");
}

void readValid(const JsonReader& j, ValidSettings& v) {
  readFields(j, v, validFields(), {"model"});
  if (j.has("model")) v.model = resolve(j.file(), j.at("model").string());
  if (v.max_tilt < 0) j.at("max_tilt").fail("must not be negative");
}

void readAcceptance(const JsonReader& j, AcceptanceThresholds& a) {
  readFields(j, a, acceptanceFields());
  if (a.max_tube_penetration < 0) j.at("max_tube_penetration").fail("must not be negative");
  if (!(a.max_resim_error > 0)) j.at("max_resim_error").fail("must be positive");
}

void readSdf(const JsonReader& j, SdfSettings& s) {
  readFields(j, s, sdfFields());
  requirePositive(j, "resolution");
  for (int a = 0; a < 3; ++a)
    if (!(s.min[a] < s.max[a])) j.fail("has min >= max on axis " + std::string(1, "xyz"[a]));
  const Eigen::Vector3d cells = (s.max - s.min) / s.resolution;
  if (cells.prod() > 64e6) j.fail("asks for more than 64 million voxels");
}

void readRope(const JsonReader& j, RopeSpec& r) {
  readFields(j, r, ropeFields());
  requirePositive(j, "length");
  requirePositive(j, "radius");
  if (r.points < 2) j.at("points").fail("must be at least 2");
}

void readFit(const JsonReader& j, FitThresholds& f) {
  readFields(j, f, fitFields());
  requirePositive(j, "max_residual_mean");
  requirePositive(j, "max_residual_max");
  requirePositive(j, "max_stretch");
  if (!(f.min_coverage >= 0 && f.min_coverage <= 1)) j.at("min_coverage").fail("must be in [0, 1]");
}

void readRobot(const JsonReader& j, RobotSpec& r, int rope_points) {
  readFields(j, static_cast<RobotSettings&>(r), robotFields(), {"urdf", "base_pose", "grippers"});
  r.urdf = resolve(j.file(), j.at("urdf").string());
  if (j.has("base_pose")) r.X_WB = j.at("base_pose").pose();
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
