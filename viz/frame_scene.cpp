#include "viz/frame_scene.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

#include "augment/mesh.h"
#include "core/input_error.h"
#include "render/layers.h"
#include "viz/cloud_layers.h"
#include "viz/environment_layers.h"
#include "viz/robot_visual_mesh.h"

namespace viz {
namespace {

using render::Colors;
using render::Points;

std::vector<Points> ropes(const augment::Example& example, const augment::RigidTransform& X,
                          const Eigen::Vector3d& c) {
  std::vector<Points> out;
  for (const augment::State& s : example.states) {
    Points rope;
    for (const Eigen::Vector3d& p : s.rope) rope.push_back(X.apply(p, c));
    out.push_back(std::move(rope));
  }
  return out;
}

}  // namespace

SdfSlice parseSdfSlice(const std::string& text) {
  SdfSlice s;
  if (text == "off") {
    s.mode = SdfSlice::Mode::kOff;
    return s;
  }
  if (text == "auto") return s;
  if (text.size() >= 3 && text[1] == '=' && (text[0] == 'x' || text[0] == 'y' || text[0] == 'z')) {
    char* end = nullptr;
    const double offset = std::strtod(text.c_str() + 2, &end);
    if (*end == '\0' && std::isfinite(offset)) {
      s.mode = SdfSlice::Mode::kFixed;
      s.axis = text[0] - 'x';
      s.offset = offset;
      return s;
    }
  }
  throw core::InputError("--sdf-slice is '" + text +
                         "', expected off, auto, or AXIS=OFFSET such as y=0.7 (metres)");
}

struct FrameScene::Layers {
  std::vector<std::unique_ptr<render::Layer>> environment;
  std::vector<std::unique_ptr<render::MeshLayer>>
      robot;                             // one per robot visual, in visuals() order
  std::vector<std::string> robot_links;  // the link of each robot layer
  std::vector<size_t> robot_vertices;    // vertex count of each robot layer
  std::vector<char> robot_red;           // drawn red: the link collides
  // The original rope and the target: the same for every step of an augmentation, so kept (and
  // cached by the renderer) until the target changes.
  std::unique_ptr<render::TubeLayer> original_ghost, target_ghost;
  std::unique_ptr<render::BoxWireframeLayer> workspace;  // the scene's: cached with the background
  Eigen::Matrix4d target_ghost_X = Eigen::Matrix4d::Zero();
  std::vector<std::unique_ptr<render::Layer>> dynamic;  // rebuilt by show()
  std::unique_ptr<render::HeatmapPlaneLayer> sdf;
  // The original's tube depths, so penetrations are judged as the acceptance check judges them.
  std::optional<augment::ExactReference> exact;
  augment::ExactSettings exact_settings;
  // The fitted recording's clouds and occluded spans, read on the first frame that shows them.
  std::optional<augment::RecordedFit> fit;
};

FrameScene::FrameScene(const pipeline::RunData& data)
    : data_(data), layers_(std::make_unique<Layers>()) {
  const augment::Scene& scene = data.resources->scene;
  std::uint16_t id = 1;
  for (std::unique_ptr<render::MeshLayer>& layer : environmentLayers(scene)) {
    layer->id = id++;
    layer->cacheable = true;  // never changes: drawn once per camera (render/layer.h)
    layers_->environment.push_back(std::move(layer));
  }
  if (data.resources->robot) {
    const augment::RobotModel& robot = *data.resources->robot;
    augment::MeshReads reads;
    for (const auto& [visual, X_WG] : robot.visuals(robot.homeJoints())) {
      const augment::TriangleMesh mesh = robotVisualMesh(visual, reads);
      const Points& vertices = mesh.vertices;
      const std::vector<Eigen::Vector3i>& triangles = mesh.triangles;
      auto layer = std::make_unique<render::MeshLayer>("robot/" + visual.link, vertices, triangles,
                                                       scene.colors.robot);
      layer->id = kRobotId;
      layer->X_WL = X_WG;
      layers_->robot_links.push_back(visual.link);
      layers_->robot_vertices.push_back(vertices.size());
      layers_->robot_red.push_back(0);
      layers_->robot.push_back(std::move(layer));
    }
  }
  layers_->workspace = std::make_unique<render::BoxWireframeLayer>(
      "workspace", scene.workspace.min, scene.workspace.max, Eigen::Vector3f(0.35f, 0.35f, 0.4f),
      1.5f);
  layers_->workspace->cacheable = true;
  if (data.resources->geometry) {
    layers_->exact_settings = augment::exactSettings(scene);
    layers_->exact = augment::exactReference(*data.resources->geometry, data.resources->sdf,
                                             data.original, data.moved, layers_->exact_settings);
  }
}

FrameScene::~FrameScene() = default;

std::vector<Arrow> FrameScene::arrowsFor(const FrameContent& content,
                                         const ViewOptions& options) const {
  if (!content.aug || content.step < 0) return {};
  const augment::TraceStep& step = content.aug->trace.steps.at(content.step);
  const augment::TransformedPoints q(data_.moved, content.X.value_or(step.X));
  return stepArrows(step, q, data_.run.settings.weights, options.groups);
}

void FrameScene::show(const FrameContent& content, const ViewOptions& options) {
  const augment::Scene& scene = data_.resources->scene;
  const augment::Example& original = data_.original;
  const Eigen::Vector3d& c = data_.moved.centroid;
  const double radius = scene.rope.radius;
  const int states = static_cast<int>(original.states.size());
  const Colors state_colors =
      render::colorSequence(scene.colors.rope_first, scene.colors.rope_last, states);
  std::vector<std::unique_ptr<render::Layer>>& dynamic = layers_->dynamic;
  dynamic.clear();

  // Where the rope and grippers are: a step's transform of the original, or the augmented example.
  const augment::AugmentationResult* aug = content.aug;
  const bool at_step = aug && content.step >= 0;
  const augment::TraceStep* step = at_step ? &aug->trace.steps.at(content.step) : nullptr;
  X_ = content.X ? *content.X : step ? step->X : aug ? aug->final : augment::RigidTransform{};
  const bool after_ik = !aug || !at_step || step->phase == augment::TracePhase::kIk ||
                        step->phase == augment::TracePhase::kCheck;
  const augment::Example& shown = aug && (!at_step || after_ik) ? aug->augmented : original;
  std::vector<Points> rope = at_step ? ropes(original, X_, c) : ropes(shown, {}, c);
  rope_ = rope;
  Points grippers;
  for (int s = 0; s < states; ++s) {
    for (int k = 0; k < 2; ++k) {
      grippers.push_back(at_step ? X_.apply(original.states[s].grippers[k], c)
                                 : shown.states[s].grippers[k]);
    }
  }

  if (options.rope) {
    auto tube = std::make_unique<render::TubeLayer>("rope", rope, radius, state_colors);
    tube->id = kRopeId;
    tube->xray_alpha = options.xray ? kXrayAlpha : 0.0f;
    dynamic.push_back(std::move(tube));
  }
  if (options.grippers) {
    Colors colors(grippers.size(), scene.colors.gripper);
    auto layer = std::make_unique<render::PointsLayer>("grippers", grippers, 1.8 * radius, colors);
    layer->id = kGripperId;
    dynamic.push_back(std::move(layer));
  }
  if (!layers_->original_ghost) {
    layers_->original_ghost = std::make_unique<render::TubeLayer>(
        "original", ropes(original, {}, c), radius, state_colors);
    layers_->original_ghost->alpha = 0.28f;
    layers_->original_ghost->cacheable = true;
  }
  layers_->original_ghost->enabled = aug && options.original_ghost;
  const bool target_ghost =
      aug && options.target_ghost && aug->method == augment::Method::kOptimize;
  if (target_ghost) {
    const Eigen::Matrix4d X_target = aug->target.worldMatrix(c);
    if (!layers_->target_ghost || layers_->target_ghost_X != X_target) {
      layers_->target_ghost = std::make_unique<render::TubeLayer>(
          "target", ropes(original, aug->target, c), radius, state_colors);
      layers_->target_ghost->alpha = 0.14f;
      layers_->target_ghost->cacheable = true;
      layers_->target_ghost_X = X_target;
    }
  }
  if (layers_->target_ghost) layers_->target_ghost->enabled = target_ghost;
  layers_->workspace->enabled = options.workspace;

  // Marks: newly penetrating tube segments (red, over everything) of a candidate the check judges
  // (the final result, or a step from IK on; during the descent the occupancy arrows show
  // penetration), and with `contacts` the contact points with their support normals.
  marks_ = {};
  if (options.cloud) {
    if (!layers_->fit) {
      layers_->fit = augment::readRecordedFit(data_.original_file, scene.rope.points);
      if (!layers_->fit) {
        throw core::InputError(data_.original_file,
                               "has no \"fit\" block: --cloud draws the depth clouds of a "
                               "recording fitted by fit-rope");
      }
    }
    auto cloud = cloudLayer(*layers_->fit, X_, c);
    cloud->id = kCloudId;
    for (const Points& points : layers_->fit->clouds)
      marks_.cloud_points += static_cast<int>(points.size());
    dynamic.push_back(std::move(cloud));
    if (auto spans = occludedLayer(*layers_->fit, rope, radius)) {
      spans->id = kRopeId;
      spans->on_top = true;  // a mark, as the penetrations: the rope's x-ray would tint it
      marks_.occluded = true;
      dynamic.push_back(std::move(spans));
    }
  }
  if (aug && after_ik && layers_->exact) {
    // exactCheck reads the ropes from an example and the occupancy from moved points; only the
    // ropes matter here (a Gaussian result is not a rigid move of the moved points).
    augment::Example drawn = original;
    for (int s = 0; s < states; ++s) drawn.states[s].rope = rope[s];
    marks_.penetrations =
        augment::exactCheck(*data_.resources->geometry, data_.resources->sdf, *layers_->exact,
                            drawn, augment::TransformedPoints(data_.moved, X_),
                            layers_->exact_settings)
            .penetrations;
    if (!marks_.penetrations.empty()) {
      std::vector<Points> segments;
      for (const augment::TubePenetration& p : marks_.penetrations) {
        segments.push_back({rope[p.state][p.segment], rope[p.state][p.segment + 1]});
      }
      auto layer =
          std::make_unique<render::TubeLayer>("penetrations", std::move(segments), 1.15 * radius,
                                              Colors(marks_.penetrations.size(), kCollisionColor));
      layer->id = kRopeId;
      layer->on_top = true;
      dynamic.push_back(std::move(layer));
    }
  }
  if (options.contacts) {
    const double threshold = augment::exactSettings(scene).threshold;
    marks_.contacts = contactMarks(data_.resources->sdf, rope, threshold);
    if (aug) {
      // Against the original's contacts, point by point: gained ones and lost ones stand out.
      const std::vector<ContactMark> before =
          contactMarks(data_.resources->sdf, ropes(original, {}, c), threshold);
      const auto in = [](const std::vector<ContactMark>& marks, const ContactMark& m) {
        return std::any_of(marks.begin(), marks.end(), [&](const ContactMark& o) {
          return o.state == m.state && o.point == m.point;
        });
      };
      for (ContactMark& m : marks_.contacts) m.gained = !in(before, m);
      for (const ContactMark& m : before) {
        if (!in(marks_.contacts, m)) marks_.lost.push_back(rope[m.state][m.point]);
      }
      if (options.original_ghost) marks_.original_contacts = before;
    }
    const auto add_marks = [&](const std::vector<ContactMark>& marks, bool is_original) {
      if (marks.empty()) return;
      Points points, origins, normals;
      Colors colors;
      for (const ContactMark& m : marks) {
        points.push_back(m.surface_W);
        origins.push_back(m.surface_W);
        normals.push_back(4 * radius * m.normal_W);
        colors.push_back(is_original ? kOriginalContactColor
                         : m.gained  ? kGainedContactColor
                                     : supportColor(m.support));
      }
      const std::string name = is_original ? "contacts/original" : "contacts";
      // The original's contacts are hollow rings in the touched face's plane, the shown rope's
      // filled dots: where both are, the dot sits in the ring.
      std::unique_ptr<render::Layer> dots;
      if (is_original) {
        Points ring;
        for (const ContactMark& m : marks) {
          const Eigen::Vector3d u = m.normal_W.unitOrthogonal(), v = m.normal_W.cross(u);
          constexpr int kSides = 16;
          for (int k = 0; k < kSides; ++k) {
            for (const int j : {k, k + 1}) {
              const double a = 2 * M_PI * j / kSides;
              ring.push_back(m.surface_W + 0.9 * radius * (std::cos(a) * u + std::sin(a) * v));
            }
          }
        }
        dots = std::make_unique<render::LinesLayer>(name + "/rings", ring,
                                                    Colors{kOriginalContactColor}, 2.0f);
      } else {
        dots =
            std::make_unique<render::PointsLayer>(name + "/points", points, 0.5 * radius, colors);
      }
      auto arrows = std::make_unique<render::ArrowsLayer>(name + "/normals", origins, normals,
                                                          colors, 1.0, 0.12 * radius);
      for (render::Layer* layer : {dots.get(), static_cast<render::Layer*>(arrows.get())}) {
        layer->id = kArrowId;
        layer->on_top = true;  // the marks lie on the surface under the rope
      }
      dynamic.push_back(std::move(dots));
      dynamic.push_back(std::move(arrows));
    };
    add_marks(marks_.original_contacts, true);
    add_marks(marks_.contacts, false);
    if (!marks_.lost.empty()) {
      auto lost =
          std::make_unique<render::PointsLayer>("contacts/lost", marks_.lost, 0.6 * radius,
                                                Colors(marks_.lost.size(), kLostContactColor));
      lost->id = kArrowId;
      lost->on_top = true;
      dynamic.push_back(std::move(lost));
    }
  }

  // Robot at one state's joints: recorded joints (translucent) until IK has run.
  const int robot_state = options.robot_state < 0 ? states + options.robot_state
                                                  : std::min(options.robot_state, states - 1);
  const bool draw_robot = options.robot && data_.resources->robot && !shown.joint_names.empty() &&
                          robot_state >= 0 && robot_state < states;
  for (const auto& layer : layers_->robot) layer->enabled = draw_robot;
  if (draw_robot) {
    const augment::RobotModel& robot = *data_.resources->robot;
    const std::vector<double> joints = augment::robotJoints(robot, shown, robot_state);
    const auto visuals = robot.visuals(joints);
    // Links within the scene's collision margin of the environment are drawn red (the exact
    // check of robot_collision.h at the shown joints).
    std::vector<augment::LinkCollision> colliding;
    if (data_.resources->robot_collision) {
      colliding = data_.resources->robot_collision->collisions(
          joints, data_.resources->scene.robot.collision_margin);
    }
    for (size_t i = 0; i < visuals.size() && i < layers_->robot.size(); ++i) {
      layers_->robot[i]->X_WL = visuals[i].second;
      layers_->robot[i]->alpha = options.robot_alpha * (after_ik ? 1.0f : 0.4f);
      layers_->robot[i]->cacheable = true;  // the cache compares its pose and alpha
      const bool red = std::any_of(colliding.begin(), colliding.end(), [&](const auto& collision) {
        return collision.link == layers_->robot_links[i];
      });
      if (red != (layers_->robot_red[i] != 0)) {
        layers_->robot[i]->setVertexColors(
            red ? render::Colors(layers_->robot_vertices[i], kCollisionColor) : render::Colors{});
        layers_->robot_red[i] = red;
      }
    }
  }

  // Arrows, one scale for the frame unless the caller fixed it (figures share one across panels).
  arrows_ = arrowsFor(content, options);
  const ArrowScales frame_scales = viz::arrowScales(arrows_, options.arrow_length);
  for (int k = 0; k < 2; ++k) {
    arrow_scales_[k] = options.arrow_scales[k] > 0 ? options.arrow_scales[k] : frame_scales[k];
  }
  for (const ArrowKind kind : {kPointArrows, kRigidArrows}) {
    // Arrows shorter than the tube's radius would hide inside it: drawn at that length. Rigid
    // fields are thinner, so they read as a field behind the per-point arrows.
    const double min_length = 1.5 * radius;
    Points origins, vectors;
    Colors colors;
    for (const Arrow& a : arrows_) {
      if (a.kind != kind) continue;
      Eigen::Vector3d v = arrow_scales_[kind] * a.vector;
      const double n = v.norm();
      if (n == 0) continue;
      if (n < min_length) v *= min_length / n;
      origins.push_back(a.origin);
      vectors.push_back(v);
      colors.push_back(a.color);
    }
    if (origins.empty()) continue;
    auto layer = std::make_unique<render::ArrowsLayer>(
        kind == kPointArrows ? "arrows/points" : "arrows/rigid", origins, vectors, colors, 1.0,
        (kind == kPointArrows ? 0.25 : 0.15) * radius);
    layer->id = kArrowId;
    layer->on_top = options.arrows_on_top;
    dynamic.push_back(std::move(layer));
  }

  // The SDF slice.
  layers_->sdf.reset();
  if (options.sdf.mode != SdfSlice::Mode::kOff) {
    int axis = options.sdf.axis;
    double offset = options.sdf.offset;
    if (options.sdf.mode == SdfSlice::Mode::kAuto) {
      // Horizontal, just below the moved rope point nearest the environment: where its contact
      // is (a plane through the point would coincide with a supporting face).
      axis = 2;
      double best = std::numeric_limits<double>::infinity();
      for (const Points& r : rope) {
        for (const Eigen::Vector3d& p : r) {
          const double d = data_.resources->sdf.value(p);
          if (d < best) {
            best = d;
            offset = p.z() - 2 * radius;
          }
        }
      }
    }
    const augment::SignedDistanceField& sdf = data_.resources->sdf;
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    // The plane spans the rope's box grown by a margin (a plane across the whole grid would veil
    // the scene), clipped to the grid, sampled at the grid's resolution.
    const Eigen::Vector3d grid_lo = sdf.origin;
    const Eigen::Vector3d grid_hi =
        sdf.origin + sdf.resolution * (sdf.dims.cast<double>().array() - 1).matrix();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (const Points& r : rope) {
      for (const Eigen::Vector3d& p : r) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    constexpr double kMargin = 0.15;
    lo = (lo.array() - kMargin).max(grid_lo.array());
    hi = (hi.array() + kMargin).min(grid_hi.array()).max(lo.array() + sdf.resolution);
    const int cols = std::max(2, static_cast<int>(std::ceil((hi[a] - lo[a]) / sdf.resolution)) + 1);
    const int rows = std::max(2, static_cast<int>(std::ceil((hi[b] - lo[b]) / sdf.resolution)) + 1);
    std::vector<double> values(static_cast<size_t>(rows) * cols);
    for (int r = 0; r < rows; ++r) {
      for (int col = 0; col < cols; ++col) {
        Eigen::Vector3d p;
        p[axis] = offset;
        p[a] = lo[a] + (hi[a] - lo[a]) * col / (cols - 1);
        p[b] = lo[b] + (hi[b] - lo[b]) * r / (rows - 1);
        values[static_cast<size_t>(r) * cols + col] = sdf.value(p);
      }
    }
    layers_->sdf = std::make_unique<render::HeatmapPlaneLayer>(
        "sdf", axis, offset, Eigen::Vector2d(lo[a], lo[b]), Eigen::Vector2d(hi[a], hi[b]), rows,
        cols, std::move(values),
        render::Colormap{render::ColormapKind::kDiverging, -options.sdf.range, options.sdf.range});
    layers_->sdf->alpha = 0.7f;
    layers_->sdf->depth_prepass = false;
  }
}

std::vector<render::Layer*> FrameScene::layers() const {
  std::vector<render::Layer*> out;
  for (const auto& l : layers_->environment) out.push_back(l.get());
  for (const auto& l : layers_->robot) out.push_back(l.get());
  for (render::Layer* layer : std::initializer_list<render::Layer*>{
           layers_->workspace.get(), layers_->original_ghost.get(), layers_->target_ghost.get()}) {
    if (layer) out.push_back(layer);
  }
  for (const auto& l : layers_->dynamic) out.push_back(l.get());
  if (layers_->sdf) out.push_back(layers_->sdf.get());
  return out;
}

std::optional<render::Colormap> FrameScene::sdfColormap() const {
  if (!layers_->sdf) return std::nullopt;
  return layers_->sdf->colormap();
}

InsetCamera FrameScene::insetCamera(InsetView view, const render::Camera& main, int width,
                                    int height) const {
  return viz::insetCamera(view, rope_, data_.resources->sdf,
                          augment::exactSettings(data_.resources->scene).threshold, main, width,
                          height);
}

ArrowScales sharedArrowScales(const FrameScene& scene, const augment::AugmentationResult& r,
                              const std::vector<int>& steps,
                              const std::vector<ViewOptions>& views) {
  std::vector<Arrow> all;
  for (const ViewOptions& view : views) {
    for (int step : steps) {
      const std::vector<Arrow> a = scene.arrowsFor({&r, step, std::nullopt}, view);
      all.insert(all.end(), a.begin(), a.end());
    }
  }
  return arrowScales(all, views.front().arrow_length);
}

ViewOptions withArrowScales(ViewOptions view, const ArrowScales& scales) {
  for (int k = 0; k < 2; ++k) {
    if (view.arrow_scales[k] <= 0) view.arrow_scales[k] = scales[k];
  }
  return view;
}

}  // namespace viz
