#include "viz/web_export.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "augment/mesh.h"
#include "augment/solver.h"
#include "core/input_error.h"
#include "viz/contact_marks.h"
#include "viz/contribution_arrows.h"
#include "viz/frame_scene.h"
#include "viz/robot_visual_mesh.h"

namespace viz {
namespace {

using nlohmann::json;

// Appends typed arrays to one buffer and returns their header references. Buffer 0 is data.js's,
// buffer 1 the one the page loads after its first frame (WebData::deferred).
class BinaryWriter {
 public:
  explicit BinaryWriter(int buffer) : buffer_(buffer) {}
  json f32(const std::vector<float>& v) { return add("f32", v.data(), v.size(), 4); }
  json u32(const std::vector<std::uint32_t>& v) { return add("u32", v.data(), v.size(), 4); }
  json u16(const std::vector<std::uint16_t>& v) { return add("u16", v.data(), v.size(), 2); }
  json u8(const std::vector<std::uint8_t>& v) { return add("u8", v.data(), v.size(), 1); }
  std::string take() { return std::move(bytes_); }

 private:
  json add(const char* type, const void* data, size_t count, size_t size) {
    bytes_.resize((bytes_.size() + 3) / 4 * 4, '\0');  // every array starts 4-byte aligned
    const size_t offset = bytes_.size();
    bytes_.append(static_cast<const char*>(data), count * size);
    json ref = {{"type", type}, {"offset", offset}, {"count", count}};
    if (buffer_ != 0) ref["buffer"] = buffer_;
    return ref;
  }
  int buffer_;
  std::string bytes_;
};

void push(std::vector<float>& out, const Eigen::Vector3d& p) {
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(p[k]));
}

json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
json color(const Eigen::Vector3f& c) {
  return {c.x(), c.y(), c.z()};
}

// Row-major 3×4 of an isometry.
void pushPose(std::vector<float>& out, const Eigen::Isometry3d& X) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) out.push_back(static_cast<float>(X.matrix()(r, c)));
  }
}
json poseJson(const Eigen::Isometry3d& X) {
  json out = json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) out.push_back(X.matrix()(r, c));
  }
  return out;
}
Eigen::Isometry3d worldPose(const augment::RigidTransform& X, const Eigen::Vector3d& c) {
  return Eigen::Isometry3d(X.worldMatrix(c));
}

json meshJson(BinaryWriter& bin, const std::vector<Eigen::Vector3d>& vertices,
              const std::vector<Eigen::Vector3i>& triangles) {
  std::vector<float> positions;
  for (const Eigen::Vector3d& p : vertices) push(positions, p);
  std::vector<std::uint32_t> indices;
  for (const Eigen::Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k) indices.push_back(static_cast<std::uint32_t>(t[k]));
  }
  return {{"positions", bin.f32(positions)}, {"triangles", bin.u32(indices)}};
}

// What the shared scene and robot give each run.
struct SceneContext {
  const pipeline::SceneResources* resources = nullptr;
  std::vector<std::string> robot_links;  // the link of each visual, in visuals() order
  double contact_threshold = 0;
  augment::ExactSettings exact;
};

// The robot at every state of an example: poses (state × visual × 12) and collision flags.
json robotStates(BinaryWriter& bin, const SceneContext& ctx, const augment::Example& example) {
  const pipeline::SceneResources& res = *ctx.resources;
  if (!res.robot || example.joint_names.empty()) return nullptr;
  std::vector<float> poses;
  std::vector<std::uint8_t> red;
  for (int s = 0; s < static_cast<int>(example.states.size()); ++s) {
    const std::vector<double> joints = augment::robotJoints(*res.robot, example, s);
    std::vector<augment::LinkCollision> colliding;
    if (res.robot_collision) {
      colliding = res.robot_collision->collisions(joints, res.scene.robot.collision_margin);
    }
    for (const auto& [visual, X_WG] : res.robot->visuals(joints)) {
      pushPose(poses, X_WG);
      red.push_back(std::any_of(colliding.begin(), colliding.end(),
                                [&, &link = visual.link](const augment::LinkCollision& c) {
                                  return c.link == link;
                                })
                        ? 1
                        : 0);
    }
  }
  return {{"poses", bin.f32(poses)}, {"colliding", bin.u8(red)}};
}

std::vector<std::vector<Eigen::Vector3d>> ropesOf(const augment::Example& example) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const augment::State& s : example.states) out.push_back(s.rope);
  return out;
}

std::vector<std::vector<Eigen::Vector3d>> movedRopes(const augment::Example& example,
                                                     const augment::RigidTransform& X,
                                                     const Eigen::Vector3d& c) {
  std::vector<std::vector<Eigen::Vector3d>> out = ropesOf(example);
  for (auto& rope : out) {
    for (Eigen::Vector3d& p : rope) p = X.apply(p, c);
  }
  return out;
}

// Per-frame lists (contact marks, penetrations) gathered over frames, with offsets per frame.
struct MarkLists {
  std::vector<std::uint32_t> contact_offsets{0}, penetration_offsets{0};
  std::vector<float> contact_surface, contact_normal;
  std::vector<std::uint8_t> contact_support;
  std::vector<std::uint16_t> penetrations;  // (state, segment) pairs

  void add(const std::vector<ContactMark>& marks,
           const std::vector<augment::TubePenetration>& pens) {
    for (const ContactMark& m : marks) {
      push(contact_surface, m.surface_W);
      push(contact_normal, m.normal_W);
      contact_support.push_back(static_cast<std::uint8_t>(m.support));
    }
    contact_offsets.push_back(static_cast<std::uint32_t>(contact_support.size()));
    for (const augment::TubePenetration& p : pens) {
      penetrations.push_back(static_cast<std::uint16_t>(p.state));
      penetrations.push_back(static_cast<std::uint16_t>(p.segment));
    }
    penetration_offsets.push_back(static_cast<std::uint32_t>(penetrations.size() / 2));
  }
  // The contacts into `contacts`, the penetrations (drawn by default) into `bin`.
  json write(BinaryWriter& bin, BinaryWriter& contacts) const {
    return {{"contact_offsets", contacts.u32(contact_offsets)},
            {"contact_surface", contacts.f32(contact_surface)},
            {"contact_normal", contacts.f32(contact_normal)},
            {"contact_support", contacts.u8(contact_support)},
            {"penetration_offsets", bin.u32(penetration_offsets)},
            {"penetrations", bin.u16(penetrations)}};
  }
};

// The penetrating tube segments of ropes (the acceptance check's exact test), as FrameScene marks
// them.
std::vector<augment::TubePenetration> penetrationsOf(
    const SceneContext& ctx, const pipeline::RunData& run, const augment::ExactReference* reference,
    const std::vector<std::vector<Eigen::Vector3d>>& ropes, const augment::RigidTransform& X) {
  if (!reference) return {};
  augment::Example drawn = run.original;
  for (size_t s = 0; s < drawn.states.size(); ++s) drawn.states[s].rope = ropes[s];
  return augment::exactCheck(*ctx.resources->geometry, ctx.resources->sdf, *reference, drawn,
                             augment::TransformedPoints(run.moved, X), ctx.exact)
      .penetrations;
}

// The steps' contact marks go to `deferred`: hidden by default, they are two thirds of the data.
json augmentationJson(BinaryWriter& bin, BinaryWriter& deferred, const SceneContext& ctx,
                      const pipeline::RunData& run, const augment::ExactReference* reference,
                      const augment::AugmentationResult& r) {
  const Eigen::Vector3d& c = run.moved.centroid;
  const augment::ObjectiveWeights& weights = run.run.settings.weights;
  std::vector<ArrowGroup> point_groups;
  for (int g = 0; g < kArrowGroupCount; ++g) {
    if (isPointGroup(static_cast<ArrowGroup>(g)))
      point_groups.push_back(static_cast<ArrowGroup>(g));
  }

  std::vector<float> X, costs, rigid, contribution_vector;
  std::vector<std::uint8_t> phase, contribution_kind;
  std::vector<std::uint16_t> outer;
  std::vector<std::uint32_t> contribution_offsets{0}, contribution_point;
  MarkLists marks;
  for (const augment::TraceStep& step : r.trace.steps) {
    pushPose(X, worldPose(step.X, c));
    phase.push_back(static_cast<std::uint8_t>(step.phase));
    outer.push_back(static_cast<std::uint16_t>(step.outer));
    for (int g = 0; g < kArrowGroupCount; ++g) {
      costs.push_back(static_cast<float>(groupCost(step, static_cast<ArrowGroup>(g))));
    }
    for (ArrowGroup g : rigidGroups()) {
      const augment::Vector6d gradient = rigidGradient(step, g, weights);
      for (int k = 0; k < 6; ++k) rigid.push_back(static_cast<float>(gradient[k]));
    }
    // The per-point arrows with their weighted vectors (stepArrows weighs them); their origins
    // are the moved points under X, which the page has.
    const augment::TransformedPoints q(run.moved, step.X);
    const std::vector<Arrow> arrows = stepArrows(step, q, weights, point_groups);
    size_t k = 0;
    for (const augment::PointContribution& pc : step.contributions) {
      if (!groupOfContribution(pc.kind)) continue;
      const Arrow& a = arrows.at(k++);
      contribution_point.push_back(static_cast<std::uint32_t>(pc.point));
      contribution_kind.push_back(static_cast<std::uint8_t>(pc.kind));
      push(contribution_vector, a.vector);
    }
    contribution_offsets.push_back(static_cast<std::uint32_t>(contribution_point.size()));
    const auto ropes = movedRopes(run.original, step.X, c);
    const bool after_ik =
        step.phase == augment::TracePhase::kIk || step.phase == augment::TracePhase::kCheck;
    marks.add(contactMarks(ctx.resources->sdf, ropes, ctx.contact_threshold),
              after_ik ? penetrationsOf(ctx, run, reference, ropes, step.X)
                       : std::vector<augment::TubePenetration>{});
  }

  // The result: the augmented example (not a rigid move of the original for the Gaussian
  // baseline).
  std::vector<float> rope, grippers;
  for (const augment::State& s : r.augmented.states) {
    for (const Eigen::Vector3d& p : s.rope) push(rope, p);
    for (const Eigen::Vector3d& g : s.grippers) push(grippers, g);
  }
  MarkLists result_marks;
  const auto result_ropes = ropesOf(r.augmented);
  result_marks.add(contactMarks(ctx.resources->sdf, result_ropes, ctx.contact_threshold),
                   penetrationsOf(ctx, run, reference, result_ropes, r.final));

  json final_costs = json::array();
  for (const augment::ObjectiveValue& v : r.final_costs) final_costs.push_back(v.weighted);
  final_costs.push_back(r.robot_cost);
  return {
      {"index", r.index},
      {"attempt", r.attempt},
      {"seed", std::to_string(r.seed)},  // 64 bits: text, JavaScript numbers hold 53
      {"method", std::string(augment::methodName(r.method))},
      {"status", std::string(augment::statusName(r.status))},
      {"accepted", r.accepted()},
      {"reasons", r.reasons},
      {"resim_error", r.check.resim_ran ? json(r.check.resim_error) : json(nullptr)},
      {"final_costs", final_costs},  // weighted, objective order, then L_robot
      {"target", poseJson(worldPose(r.target, c))},
      {"final", poseJson(worldPose(r.final, c))},
      {"steps",
       {{"count", r.trace.steps.size()},
        {"X", bin.f32(X)},
        {"phase", bin.u8(phase)},
        {"outer", bin.u16(outer)},
        {"cost", bin.f32(costs)},
        {"rigid_gradient", bin.f32(rigid)},
        {"contribution_offsets", bin.u32(contribution_offsets)},
        {"contribution_point", bin.u32(contribution_point)},
        {"contribution_kind", bin.u8(contribution_kind)},
        {"contribution_vector", bin.f32(contribution_vector)},
        {"marks", marks.write(bin, deferred)}}},
      {"result",
       {{"rope", bin.f32(rope)},
        {"grippers", bin.f32(grippers)},
        {"robot", robotStates(bin, ctx, r.augmented)},
        {"marks", result_marks.write(bin, bin)}}},
  };
}

json runJson(BinaryWriter& bin, BinaryWriter& deferred, const SceneContext& ctx,
             const pipeline::RunData& run) {
  const augment::MovedPointLayout& layout = run.moved.layout;
  std::vector<float> moved, rope, grippers;
  for (const Eigen::Vector3d& p : run.moved.points) push(moved, p);
  for (const augment::State& s : run.original.states) {
    for (const Eigen::Vector3d& p : s.rope) push(rope, p);
    for (const Eigen::Vector3d& g : s.grippers) push(grippers, g);
  }
  std::optional<augment::ExactReference> reference;
  if (ctx.resources->geometry) {
    reference = augment::exactReference(*ctx.resources->geometry, ctx.resources->sdf, run.original,
                                        run.moved, ctx.exact);
  }
  MarkLists marks;
  marks.add(contactMarks(ctx.resources->sdf, ropesOf(run.original), ctx.contact_threshold), {});
  json augs = json::array();
  for (const augment::AugmentationResult& r : run.run.augmentations) {
    augs.push_back(augmentationJson(bin, deferred, ctx, run, reference ? &*reference : nullptr, r));
  }
  return {
      {"file", run.file.string()},
      {"example", run.run.example_name},
      {"solver", std::string(augment::solverKindName(run.run.settings.solver.kind))},
      {"layout",
       {{"states", layout.states},
        {"rope_points", layout.rope_points},
        {"points_per_segment", layout.points_per_segment}}},
      {"centroid", vec(run.moved.centroid)},
      {"moved_points", bin.f32(moved)},
      {"original",
       {{"rope", bin.f32(rope)},
        {"grippers", bin.f32(grippers)},
        {"robot", robotStates(bin, ctx, run.original)},
        {"marks", marks.write(bin, bin)}}},
      {"augmentations", augs},
  };
}

}  // namespace

WebData webData(const std::vector<const pipeline::RunData*>& runs) {
  if (runs.empty()) throw core::InputError("export-web: no runs to export");
  SceneContext ctx;
  ctx.resources = runs.front()->resources.get();
  for (const pipeline::RunData* run : runs) {
    if (run->resources.get() != ctx.resources) {
      throw core::InputError(run->file.string() + ": its scene " + run->run.scene.string() +
                             " is not " + runs.front()->run.scene.string() +
                             " (one export holds runs of one scene)");
    }
  }
  const augment::Scene& scene = ctx.resources->scene;
  ctx.exact = augment::exactSettings(scene);
  ctx.contact_threshold = ctx.exact.threshold;
  BinaryWriter bin(0), deferred(1);

  json meshes = json::array();
  for (const augment::EnvironmentMesh& m : scene.environment) {
    json mesh = meshJson(bin, m.mesh.vertices, m.mesh.triangles);
    mesh["name"] = m.name;
    mesh["color"] = color(m.color);
    meshes.push_back(mesh);
  }
  json robot = nullptr;
  if (ctx.resources->robot) {
    json visuals = json::array();
    augment::MeshReads reads;
    for (const auto& [visual, X_WG] :
         ctx.resources->robot->visuals(ctx.resources->robot->homeJoints())) {
      const augment::TriangleMesh mesh = robotVisualMesh(visual, reads);  // as FrameScene draws it
      json v = meshJson(bin, mesh.vertices, mesh.triangles);
      v["link"] = visual.link;
      visuals.push_back(v);
    }
    robot = {{"visuals", visuals}, {"collision_margin", scene.robot.collision_margin}};
  }
  json cameras = json::array();
  for (const augment::CameraPreset& p : scene.cameras) {
    cameras.push_back({{"name", p.name},
                       {"eye", vec(p.eye)},
                       {"target", vec(p.target)},
                       {"up", vec(p.up)},
                       {"fov_y_deg", p.fov_y_deg},
                       {"width", p.width},
                       {"height", p.height}});
  }
  json groups = json::array();
  for (int g = 0; g < kArrowGroupCount; ++g) {
    const ArrowGroup group = static_cast<ArrowGroup>(g);
    groups.push_back({{"name", std::string(arrowGroupName(group))},
                      {"label", std::string(arrowGroupLabel(group))},
                      {"color", color(arrowGroupColor(group))},
                      {"per_point", isPointGroup(group)}});
  }
  json kinds = json::array();
  for (int k = 0; k <= static_cast<int>(augment::ContributionKind::kRobot); ++k) {
    const auto kind = static_cast<augment::ContributionKind>(k);
    kinds.push_back({{"name", std::string(augment::contributionKindName(kind))},
                     {"group", static_cast<int>(*groupOfContribution(kind))},
                     {"color", color(contributionColor(kind))}});
  }
  json supports = json::array();
  for (int s = 0; s < kSupportCount; ++s) {
    supports.push_back({{"label", std::string(supportLabel(static_cast<Support>(s)))},
                        {"color", color(supportColor(static_cast<Support>(s)))}});
  }
  json phases = json::array();
  for (auto p : {augment::TracePhase::kTarget, augment::TracePhase::kDescent,
                 augment::TracePhase::kIk, augment::TracePhase::kCheck}) {
    phases.push_back(std::string(augment::tracePhaseName(p)));
  }

  json run_list = json::array();
  for (const pipeline::RunData* run : runs) run_list.push_back(runJson(bin, deferred, ctx, *run));

  WebData out;
  out.header = {
      {"format", kWebFormat},
      {"version", kWebVersion},
      {"scene",
       {{"file", runs.front()->run.scene.string()},
        {"rope_radius", scene.rope.radius},
        {"workspace", {{"min", vec(scene.workspace.min)}, {"max", vec(scene.workspace.max)}}},
        {"colors",
         {{"background", color(scene.colors.background)},
          {"rope_first", color(scene.colors.rope_first)},
          {"rope_last", color(scene.colors.rope_last)},
          {"gripper", color(scene.colors.gripper)},
          {"robot", color(scene.colors.robot)},
          {"collision", color(kCollisionColor)},
          {"original_contact", color(kOriginalContactColor)}}},
        {"cameras", cameras},
        {"meshes", meshes}}},
      {"robot", robot},
      {"groups", groups},
      {"contribution_kinds", kinds},
      {"supports", supports},
      {"phases", phases},
      {"runs", run_list},
  };
  out.binary = bin.take();
  out.deferred = deferred.take();
  return out;
}

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t n = static_cast<std::uint8_t>(bytes[i]) << 16 |
                            static_cast<std::uint8_t>(bytes[i + 1]) << 8 |
                            static_cast<std::uint8_t>(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += kDigits[(n >> k) & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t n = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string webDataScript(const WebData& data) {
  // Invalid UTF-8 in a name is replaced rather than thrown on.
  std::string header = data.header.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string escaped;
  escaped.reserve(header.size());
  for (char ch : header) {
    // '<' occurs only inside JSON strings, where \u003c is the same character.
    if (ch == '<')
      escaped += "\\u003c";
    else
      escaped += ch;
  }
  return "// augscope export-web data (format " + std::string(kWebFormat) + " v" +
         std::to_string(kWebVersion) +
         "): see web/README.md\nwindow.AUGSCOPE_DATA = {\"header\": " + escaped +
         ",\n\"binary\": \"" + base64(data.binary) + "\"};\n";
}

std::string webDeferredScript(const WebData& data) {
  return "// augscope export-web data (format " + std::string(kWebFormat) + " v" +
         std::to_string(kWebVersion) + "), loaded after the first frame: see web/README.md\n" +
         "window.AUGSCOPE_DEFERRED = \"" + base64(data.deferred) + "\";\n";
}

}  // namespace viz
