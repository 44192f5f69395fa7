#include "augment/augmentation_io.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

#include "augment/descent_cost.h"
#include "augment/example.h"
#include "augment/json_reader.h"
#include "augment/scene_fields.h"
#include "augment/trace_file.h"
#include "core/input_error.h"

namespace augment {

namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}
json vec(const Vector6d& v) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(v[i]);
  return a;
}
json matrix(const Eigen::Matrix4d& M) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back(json::array({M(r, 0), M(r, 1), M(r, 2), M(r, 3)}));
  return rows;
}

Vector6d readVec6(const JsonReader& r) {
  const std::vector<double> v = r.numbers();
  if (v.size() != 6) r.fail("has " + std::to_string(v.size()) + " values, expected 6");
  Vector6d out;
  for (int i = 0; i < 6; ++i) out[i] = v[i];
  return out;
}
double readNumberOrNull(const JsonReader& r) {
  return r.raw().is_null() ? std::numeric_limits<double>::quiet_NaN() : r.number();
}

json objectiveCosts(const ObjectiveValues& values, bool weighted) {
  json j = json::object();
  for (int id = 0; id < kObjectiveCount; ++id) {
    j[std::string(kObjectiveNames[id])] = weighted ? values[id].weighted : values[id].cost;
  }
  return j;
}
// The objectives a run file has numbers for: those its "objectives" list names. A run written
// before an objective was added lacks that one, which then reads as cost 0, gradient 0 and its
// default weight; names this build does not know are ignored.
ObjectiveMask listedObjectives(const JsonReader& list) {
  ObjectiveMask listed{};
  for (size_t i = 0; i < list.size(); ++i) {
    const int id = objectiveId(list[i].string());
    if (id >= 0) listed[id] = true;
  }
  return listed;
}

void readObjectives(const ObjectiveMask& listed, const JsonReader& costs,
                    const JsonReader* weighted, const JsonReader* gradients,
                    ObjectiveValues& values) {
  for (int id = 0; id < kObjectiveCount; ++id) {
    if (!listed[id]) continue;
    const std::string name(kObjectiveNames[id]);
    values[id].cost = costs.at(name).number();
    if (weighted) values[id].weighted = weighted->at(name).number();
    if (gradients) values[id].gradient = readVec6(gradients->at(name));
  }
}

json weightsJson(const ObjectiveWeights& weights) {
  json j = json::object();
  for (const std::string& name : weightNames()) j[name] = weights[objectiveId(name)];
  return j;
}

json settingsToJson(const RunSettings& s) {
  json solver = fieldsJson(s.solver, solverFields());
  solver["kind"] = std::string(solverKindName(s.solver.kind));
  json valid = fieldsJson(s.valid, validFields());
  valid["model"] = s.valid.model.generic_string();
  return {
      {"method", std::string(methodName(s.augment.method))},
      {"count", s.augment.count},
      {"attempts", s.augment.attempts},
      {"trace", s.augment.trace},
      {"resimulate", s.augment.resimulate},
      {"weights", weightsJson(s.weights)},
      {"solver", solver},
      {"occupancy", fieldsJson(s.occupancy, occupancyFields())},
      {"valid", valid},
      {"acceptance", fieldsJson(s.acceptance, acceptanceFields())},
      {"robot", fieldsJson(s.robot, robotFields())},
      {"transform_bounds", fieldsJson(s.transform_bounds, transformBoundsFields())},
      {"workspace", {{"min", vec(s.workspace.min)}, {"max", vec(s.workspace.max)}}},
      {"rope_radius", s.rope_radius},
  };
}

RunSettings settingsFromJson(const JsonReader& j, const ObjectiveMask& listed) {
  RunSettings s;
  const std::string method = j.at("method").string();
  if (method != "optimize" && method != "gaussian")
    j.at("method").fail("is '" + method + "', expected optimize or gaussian");
  s.augment.method = method == "gaussian" ? Method::kGaussian : Method::kOptimize;
  s.augment.count = j.at("count").integer();
  s.augment.attempts = j.at("attempts").integer();
  s.augment.trace = j.at("trace").boolean();
  // Runs written before re-simulation and the contact solver existed: neither, the paper's solver.
  s.augment.resimulate = j.has("resimulate") && j.at("resimulate").boolean();
  const JsonReader w = j.at("weights");
  for (const std::string& name : weightNames()) {
    if (listed[objectiveId(name)]) s.weights[objectiveId(name)] = w.at(name).number();
  }
  const JsonReader so = j.at("solver");
  s.solver.kind = SolverKind::kPaper;
  if (so.has("kind") && !parseSolverKind(so.at("kind").string(), &s.solver.kind))
    so.at("kind").fail("is '" + so.at("kind").string() + "', expected paper or contact");
  s.augment.solver = s.solver.kind;
  readRunFields(so, s.solver, solverFields());
  readRunFields(j.at("occupancy"), s.occupancy, occupancyFields());
  // Runs written before learned models existed have neither model nor threshold: the tilt rule.
  const JsonReader v = j.at("valid");
  readRunFields(v, s.valid, validFields());
  if (v.has("model")) s.valid.model = v.at("model").string();
  readRunFields(j.at("acceptance"), s.acceptance, acceptanceFields());
  // Runs written before the robot checks existed have no robot section.
  if (j.has("robot")) readRunFields(j.at("robot"), s.robot, robotFields());
  readRunFields(j.at("transform_bounds"), s.transform_bounds, transformBoundsFields());
  s.workspace.min = j.at("workspace").at("min").vec3();
  s.workspace.max = j.at("workspace").at("max").vec3();
  s.rope_radius = j.at("rope_radius").number();
  return s;
}

TraceStep stepFromJson(const JsonReader& j, int point_count, const ObjectiveMask& listed) {
  TraceStep step;
  step.iteration = j.at("iteration").integer();
  step.outer = j.at("outer").integer();
  step.inner = j.at("inner").integer();
  const std::string phase = j.at("phase").string();
  const auto p = tracePhaseFromName(phase);
  if (!p) j.at("phase").fail("is '" + phase + "', expected target, descent, ik or check");
  step.phase = *p;
  step.X = RigidTransform::fromTangent(readVec6(j.at("tangent")));
  const JsonReader weighted = j.at("weighted_costs"), gradients = j.at("gradients");
  readObjectives(listed, j.at("costs"), &weighted, &gradients, step.objectives);
  step.robot_cost = readNumberOrNull(j.at("robot_cost"));
  step.step_size = j.at("step_size").number();
  const JsonReader contributions = j.at("contributions");
  for (size_t i = 0; i < contributions.size(); ++i) {
    const JsonReader c = contributions[i];
    if (c.size() != 5)
      c.fail("has " + std::to_string(c.size()) + " entries, expected 5 [point, kind, x, y, z]");
    PointContribution pc;
    pc.point = c[0].integer();
    if (pc.point < 0 || pc.point >= point_count) {
      c[0].fail("is " + std::to_string(pc.point) + ", expected 0.." +
                std::to_string(point_count - 1));
    }
    const std::string kind = c[1].string();
    const auto k = contributionKindFromName(kind);
    if (!k) c[1].fail("is an unknown contribution kind '" + kind + "'");
    pc.kind = *k;
    pc.vector = Eigen::Vector3d(c[2].number(), c[3].number(), c[4].number());
    step.contributions.push_back(pc);
  }
  return step;
}

// The example with its scene path rewritten to resolve from `dir`.
Example relocated(const Example& example, const std::filesystem::path& scene,
                  const std::filesystem::path& dir) {
  Example out = example;
  const std::filesystem::path abs_scene = std::filesystem::absolute(scene).lexically_normal();
  const std::filesystem::path abs_dir = std::filesystem::absolute(dir).lexically_normal();
  std::filesystem::path rel = abs_scene.lexically_relative(abs_dir);
  out.scene = rel.empty() ? abs_scene : rel;
  return out;
}

// Version 2: the steps of every augmentation from trace.bin beside `file`, which must agree with
// the counts augmentations.json gives.
void readCompactTrace(const std::filesystem::path& file, const std::vector<int>& steps,
                      AugmentationRun& run) {
  const std::filesystem::path path = file.parent_path() / kTraceFileName;
  // A run without steps (--no-trace) reads without its trace.bin; its transforms come from the
  // JSON's tangents then.
  bool any = false;
  for (const int n : steps) any = any || n > 0;
  if (!any && !std::filesystem::exists(path)) return;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw core::InputError(path, "does not exist or cannot be read (" + file.filename().string() +
                                     " keeps its trace there)");
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<TraceRecord> records = decodeTraceFile(bytes, path);
  if (records.size() != run.augmentations.size()) {
    throw core::InputError(path, "holds " + std::to_string(records.size()) + " augmentations, " +
                                     file.filename().string() + " " +
                                     std::to_string(run.augmentations.size()));
  }
  for (size_t a = 0; a < records.size(); ++a) {
    AugmentationResult& r = run.augmentations[a];
    if (static_cast<int>(records[a].trace.steps.size()) != steps[a]) {
      throw core::InputError(path, "has " + std::to_string(records[a].trace.steps.size()) +
                                       " steps for augmentation " + std::to_string(r.index) + ", " +
                                       file.filename().string() + " says " +
                                       std::to_string(steps[a]));
    }
    // The exact transforms: the JSON's tangents are for people and lose the last bits.
    r.target = records[a].target;
    if (!records[a].trace.steps.empty()) r.final = records[a].trace.steps.back().X;
    r.trace = std::move(records[a].trace);
  }
}

}  // namespace

RunSettings runSettings(const Scene& scene, const AugmentSettings& augment) {
  RunSettings s;
  s.augment = augment;
  s.weights = scene.weights;
  s.solver = scene.solver;
  s.solver.kind = augment.solver.value_or(scene.solver.kind);
  s.augment.solver = s.solver.kind;
  s.occupancy = scene.occupancy;
  s.valid = scene.valid;
  s.valid.learned.reset();
  s.acceptance = scene.acceptance;
  s.transform_bounds = scene.transform_bounds;
  s.workspace = scene.workspace;
  s.rope_radius = scene.rope.radius;
  s.robot = scene.robot;
  return s;
}

Scene sceneWithRunSettings(const Scene& scene, const RunSettings& settings) {
  Scene s;
  s.file = scene.file;
  s.name = scene.name;
  s.workspace = settings.workspace;
  s.transform_bounds = settings.transform_bounds;
  s.weights = settings.weights;
  s.solver = settings.solver;
  s.occupancy = settings.occupancy;
  s.valid = settings.valid;
  s.acceptance = settings.acceptance;
  s.robot = scene.robot;
  static_cast<RobotSettings&>(s.robot) = settings.robot;
  s.rope = scene.rope;
  s.rope.radius = settings.rope_radius;
  if (!s.valid.model.empty()) {
    std::error_code ec;
    const bool same =
        scene.valid.learned && std::filesystem::weakly_canonical(scene.valid.model, ec) ==
                                   std::filesystem::weakly_canonical(s.valid.model, ec);
    if (same) {
      s.valid.learned = scene.valid.learned;
    } else {
      setValidModel(s, s.valid.model);
    }
  }
  return s;
}

int AugmentationRun::accepted() const {
  int n = 0;
  for (const AugmentationResult& r : augmentations) n += r.accepted();
  return n;
}

std::string recordingFileName(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "aug_%03d.json", index);
  return name;
}

json augmentationsToJson(const AugmentationRun& run, const std::filesystem::path& dir) {
  json augmentations = json::array();
  json per_augmentation_seconds = json::array();
  for (const AugmentationResult& r : run.augmentations) {
    json costs = objectiveCosts(r.final_costs, false);
    costs["robot"] = r.robot_cost;
    json weighted = objectiveCosts(r.final_costs, true);
    weighted["robot"] = r.robot_cost;
    const CheckReport& c = r.check;
    augmentations.push_back({
        {"index", r.index},
        {"attempt", r.attempt},
        {"seed", r.seed},
        {"method", std::string(methodName(r.method))},
        {"status", std::string(statusName(r.status))},
        {"reasons", r.reasons},
        {"target", matrix(r.target.worldMatrix(run.centroid))},
        {"target_tangent", vec(r.target.tangent())},
        {"final", matrix(r.final.worldMatrix(run.centroid))},
        {"tangent", vec(r.final.tangent())},
        {"costs", costs},
        {"weighted_costs", weighted},
        {"check",
         {{"occupancy_flips", c.occupancy.flips()},
          {"occupancy_lost", c.occupancy.lost},
          {"occupancy_gained", c.occupancy.gained},
          {"penetrations", c.occupancy.penetrations},
          {"bbox_violation", c.bbox_violation},
          {"delta_min_distance", c.delta_min_distance},
          {"max_ik_error", c.max_ik_error},
          {"ik_ran", c.ik_ran},
          {"exact", c.exact},
          {"tube_depth_excess", c.max_tube_depth_excess},
          {"robot_collision_states", c.robot_collision_states},
          {"min_robot_clearance",
           std::isfinite(c.min_robot_clearance) ? json(c.min_robot_clearance) : json(nullptr)},
          {"resim_ran", c.resim_ran},
          {"resim_error", c.resim_error},
          {"resim_limit", c.resim_limit}}},
        {"recording", r.accepted() ? json(recordingFileName(r.index)) : json(nullptr)},
        {"example", exampleToJson(relocated(r.augmented, run.scene, dir))},
        {"trace_steps", r.trace.steps.size()},
    });
    per_augmentation_seconds.push_back(r.seconds);
  }
  const double rate = run.seconds > 0 ? run.augmentations.size() / run.seconds : 0.0;
  return {
      {"format", kAugmentationsFormat},
      {"version", kAugmentationsVersion},
      {"source", run.source.string()},
      {"example", run.example_name},
      {"scene", run.scene.string()},
      {"seed", run.settings.augment.seed},
      {"settings", settingsToJson(run.settings)},
      {"moved_points",
       {{"states", run.layout.states},
        {"rope_points", run.layout.rope_points},
        {"points_per_segment", run.layout.points_per_segment},
        {"count", run.layout.size()},
        {"centroid", vec(run.centroid)}}},
      {"objectives",
       json(std::vector<std::string>(kObjectiveNames.begin(), kObjectiveNames.end()))},
      {"summary",
       {{"count", run.augmentations.size()},
        {"accepted", run.accepted()},
        {"rejected", static_cast<int>(run.augmentations.size()) - run.accepted()}}},
      {"augmentations", augmentations},
      {"timing",
       {{"seconds", run.seconds},
        {"augmentations_per_second", rate},
        {"per_augmentation_seconds", per_augmentation_seconds}}},
  };
}

AugmentationRun augmentationsFromJson(const json& doc, const std::filesystem::path& file) {
  const JsonReader root(doc, file);
  const std::string format = root.at("format").string();
  if (format != kAugmentationsFormat) {
    root.at("format").fail("is '" + format + "', expected " + kAugmentationsFormat);
  }
  const int version = root.at("version").integer();
  if (version != 1 && version != kAugmentationsVersion) {
    root.at("version").fail("is " + std::to_string(version) + ", expected 1 or " +
                            std::to_string(kAugmentationsVersion) +
                            " (written by a newer augscope)");
  }
  AugmentationRun run;
  run.compact_trace = version >= 2;
  run.source = root.at("source").string();
  run.example_name = root.at("example").string();
  run.scene = root.at("scene").string();
  const ObjectiveMask listed = listedObjectives(root.at("objectives"));
  run.recorded = listed;
  run.settings = settingsFromJson(root.at("settings"), listed);
  if (!root.at("seed").raw().is_number_unsigned())
    root.at("seed").fail("is not an unsigned integer");
  run.settings.augment.seed = root.at("seed").raw().get<std::uint64_t>();
  const JsonReader mp = root.at("moved_points");
  run.layout.states = mp.at("states").integer();
  run.layout.rope_points = mp.at("rope_points").integer();
  run.layout.points_per_segment = mp.at("points_per_segment").integer();
  if (run.layout.states < 1 || run.layout.rope_points < 2 || run.layout.points_per_segment < 1) {
    mp.fail("describes no points (states ≥ 1, rope_points ≥ 2, points_per_segment ≥ 1)");
  }
  if (mp.at("count").integer() != run.layout.size()) {
    mp.at("count").fail("is " + std::to_string(mp.at("count").integer()) + ", but the layout has " +
                        std::to_string(run.layout.size()) + " points");
  }
  run.centroid = mp.at("centroid").vec3();
  if (root.has("timing")) run.seconds = root.at("timing").at("seconds").number();

  const JsonReader list = root.at("augmentations");
  std::vector<int> trace_steps;
  for (size_t i = 0; i < list.size(); ++i) {
    const JsonReader a = list[i];
    AugmentationResult r;
    r.index = a.at("index").integer();
    r.attempt = a.at("attempt").integer();
    if (!a.at("seed").raw().is_number_unsigned()) a.at("seed").fail("is not an unsigned integer");
    r.seed = a.at("seed").raw().get<std::uint64_t>();
    r.method = a.at("method").string() == "gaussian" ? Method::kGaussian : Method::kOptimize;
    const std::string status = a.at("status").string();
    if (status == "accepted") {
      r.status = AugmentationStatus::kAccepted;
    } else if (status == "rejected") {
      r.status = AugmentationStatus::kRejected;
    } else {
      a.at("status").fail("is '" + status + "', expected accepted or rejected");
    }
    r.reasons.clear();
    const JsonReader reasons = a.at("reasons");
    for (size_t k = 0; k < reasons.size(); ++k) r.reasons.push_back(reasons[k].string());
    r.target = RigidTransform::fromTangent(readVec6(a.at("target_tangent")));
    r.final = RigidTransform::fromTangent(readVec6(a.at("tangent")));
    const JsonReader weighted = a.at("weighted_costs");
    readObjectives(listed, a.at("costs"), &weighted, nullptr, r.final_costs);
    r.robot_cost = a.at("costs").at("robot").number();
    const JsonReader c = a.at("check");
    r.check.occupancy.lost = c.at("occupancy_lost").integer();
    r.check.occupancy.gained = c.at("occupancy_gained").integer();
    r.check.occupancy.penetrations = c.at("penetrations").integer();
    r.check.bbox_violation = c.at("bbox_violation").number();
    r.check.delta_min_distance = c.at("delta_min_distance").number();
    r.check.max_ik_error = c.at("max_ik_error").number();
    r.check.ik_ran = c.at("ik_ran").boolean();
    // Keys added with the exact checks (2026-12-18); older runs have none of them.
    if (c.has("exact")) r.check.exact = c.at("exact").boolean();
    c.read("tube_depth_excess", r.check.max_tube_depth_excess);
    c.read("robot_collision_states", r.check.robot_collision_states);
    if (c.has("min_robot_clearance") && !c.at("min_robot_clearance").raw().is_null())
      r.check.min_robot_clearance = c.at("min_robot_clearance").number();
    if (c.has("resim_ran")) r.check.resim_ran = c.at("resim_ran").boolean();
    c.read("resim_error", r.check.resim_error);
    c.read("resim_limit", r.check.resim_limit);
    r.augmented = exampleFromJson(a.at("example").raw(), file, run.layout.rope_points);
    if (run.compact_trace) {
      trace_steps.push_back(a.at("trace_steps").integer());
    } else {
      // Version 1 kept every step inline, evaluated.
      const JsonReader trace = a.at("trace");
      for (size_t k = 0; k < trace.size(); ++k) {
        r.trace.steps.push_back(stepFromJson(trace[k], run.layout.size(), listed));
      }
    }
    run.augmentations.push_back(std::move(r));
  }
  // A run of no augmentations has no steps to read.
  if (run.compact_trace && !run.augmentations.empty()) readCompactTrace(file, trace_steps, run);
  return run;
}

AugmentationRun loadAugmentations(const std::filesystem::path& file) {
  return augmentationsFromJson(readJsonFile(file), file);
}

std::string traceCsv(const AugmentationRun& run) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "aug,attempt,step,outer,inner,phase";
  for (const std::string_view name : kObjectiveNames) csv << ',' << name;
  csv << ",robot,descent_weighted,step_size\n";
  auto row = [&](const AugmentationResult& r, int step, int outer, int inner, TracePhase phase,
                 const ObjectiveValues& values, double robot, double step_size) {
    csv << r.index << ',' << r.attempt << ',' << step << ',' << outer << ',' << inner << ','
        << tracePhaseName(phase);
    for (int id = 0; id < kObjectiveCount; ++id) csv << ',' << values[id].cost;
    csv << ',';
    if (std::isfinite(robot)) csv << robot;
    csv << ',' << descentWeightedCost(values) << ',' << step_size << '\n';
  };
  for (const AugmentationResult& r : run.augmentations) {
    if (r.trace.steps.empty()) {
      row(r, 0, 0, 0, TracePhase::kCheck, r.final_costs, r.robot_cost, 0);
      continue;
    }
    for (const TraceStep& s : r.trace.steps) {
      row(r, s.iteration, s.outer, s.inner, s.phase, s.objectives, s.robot_cost, s.step_size);
    }
  }
  return csv.str();
}

void writeAugmentationOutputs(const AugmentationRun& run, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw core::InputError(dir.string() + ": cannot create the output folder: " + ec.message());
  // augmentations.json is written last and marks DIR complete (batch --resume trusts it): drop an
  // earlier run's first, so a write killed half-way never leaves it beside this run's files.
  std::filesystem::remove(dir / "augmentations.json", ec);
  std::set<std::string> written;
  for (const AugmentationResult& r : run.augmentations) {
    if (!r.accepted()) continue;
    const std::string name = recordingFileName(r.index);
    saveExample(relocated(r.augmented, run.scene, dir), dir / name);
    written.insert(name);
  }
  const std::regex stale("aug_[0-9]{3,}\\.json");
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, stale) && !written.count(name))
      std::filesystem::remove(entry.path());
  }
  writeFileAtomically(dir / "trace.csv", traceCsv(run));
  std::vector<TraceSource> traces;
  for (const AugmentationResult& r : run.augmentations) traces.push_back({&r.target, &r.trace});
  writeFileAtomically(dir / kTraceFileName, encodeTraceFile(traces));
  // Compact (no indentation); pretty-print with `jq . augmentations.json`.
  writeFileAtomically(dir / "augmentations.json", augmentationsToJson(run, dir).dump() + "\n");
}

}  // namespace augment
