#include "augment/scene_fields.h"

#include "augment/objective_ids.h"

namespace augment {

std::span<const Field<SolverSettings>> solverFields() {
  using S = SolverSettings;
  static const Field<S> fields[] = {
      {"outer_steps", &S::outer_steps, "outer iterations: a new target, then descent and IK"},
      {"inner_steps", &S::inner_steps, "descent steps per outer iteration"},
      {"inner_steps_last", &S::inner_steps_last, "descent steps of the last outer iteration"},
      {"step_size", &S::step_size, "the first descent step (tangent units)"},
      {"step_decay", &S::step_decay, "the step's factor per descent step, in (0, 1]"},
      {"inner_stop", &S::inner_stop, "a descent ends when its step is shorter than this"},
      {"outer_stop", &S::outer_stop, "the outer loop ends when T moves less than this"},
      {"gradient_clip_translation", &S::gradient_clip_translation, "largest translation step (m)"},
      {"gradient_clip_rotation", &S::gradient_clip_rotation, "largest rotation step (rad)"},
      {"gaussian_sigma_position", &S::gaussian_sigma_position,
       "Gaussian baseline: noise on rope, gripper and action coordinates (m)"},
      {"gaussian_sigma_joint", &S::gaussian_sigma_joint,
       "Gaussian baseline: noise on the joints (rad)"},
  };
  return fields;
}

std::span<const Field<OccupancySettings>> occupancyFields() {
  using S = OccupancySettings;
  static const Field<S> fields[] = {
      {"contact_margin", &S::contact_margin,
       "O(p) = [SDF(p) < rope radius + margin]: a point this close is in contact (m)"},
      {"penetration_tolerance", &S::penetration_tolerance,
       "deeper than this inside is a new penetration (m)"},
      {"points_per_segment", &S::points_per_segment, "densification of the rope for occupancy"},
  };
  return fields;
}

std::span<const Field<ValidSettings>> validFields() {
  using S = ValidSettings;
  static const Field<S> fields[] = {
      {"max_tilt", &S::max_tilt,
       "rope tilt about horizontal axes that starts to cost, without a model (rad)"},
      {"threshold", &S::threshold, "a learned model's cost is max(threshold, f(T)) (m)", false},
  };
  return fields;
}

std::span<const Field<AcceptanceThresholds>> acceptanceFields() {
  using S = AcceptanceThresholds;
  static const Field<S> fields[] = {
      {"max_occupancy_flips", &S::max_occupancy_flips,
       "rope points that may change contact (exact geometry)"},
      {"max_bbox_violation", &S::max_bbox_violation, "largest distance outside the workspace (m)"},
      {"max_delta_min_distance", &S::max_delta_min_distance,
       "largest change of the rope's distance to the environment (m)"},
      {"max_ik_error", &S::max_ik_error, "largest tool-link to held-point distance (m)"},
      {"max_tube_penetration", &S::max_tube_penetration,
       "rope-tube depth into the meshes beyond the original's, exact geometry (m)", false},
      {"max_resim_error", &S::max_resim_error,
       "largest mean point error of a re-simulation from the first state (m)", false},
  };
  return fields;
}

std::span<const Field<SdfSettings>> sdfFields() {
  using S = SdfSettings;
  static const Field<S> fields[] = {
      {"resolution", &S::resolution, "grid spacing (m)"},
      {"min", &S::min, "the grid's lower corner (m)"},
      {"max", &S::max, "the grid's upper corner (m)"},
  };
  return fields;
}

std::span<const Field<RopeSpec>> ropeFields() {
  using S = RopeSpec;
  static const Field<S> fields[] = {
      {"points", &S::points, "points per rope state"},
      {"length", &S::length, "rest length (m)"},
      {"radius", &S::radius, "tube radius (m)"},
  };
  return fields;
}

std::span<const Field<RobotSettings>> robotFields() {
  using S = RobotSettings;
  static const Field<S> fields[] = {
      {"collision_margin", &S::collision_margin,
       "every link keeps this distance from the environment, in IK and the final check (m)", false},
      {"ik_attempts", &S::ik_attempts, "IK starts per state before the state counts as colliding",
       false},
  };
  return fields;
}

std::span<const Field<TransformBounds>> transformBoundsFields() {
  using S = TransformBounds;
  static const Field<S> fields[] = {
      {"translation_min", &S::translation_min, "the target's translation, lower bound (m)"},
      {"translation_max", &S::translation_max, "the target's translation, upper bound (m)"},
      {"rotation_min", &S::rotation_min,
       "the target's rotation vector about the rope centroid, world axes, lower bound (rad)"},
      {"rotation_max", &S::rotation_max, "the same, upper bound (rad)"},
  };
  return fields;
}

std::span<const Field<FitThresholds>> fitFields() {
  using S = FitThresholds;
  static const Field<S> fields[] = {
      {"max_residual_mean", &S::max_residual_mean,
       "fit-rope: largest mean cloud distance to the fitted tube's surface (m)"},
      {"max_residual_max", &S::max_residual_max, "fit-rope: the largest such distance (m)"},
      {"min_coverage", &S::min_coverage,
       "fit-rope: least share of the fitted curve with cloud points within 1 cm of the tube"},
      {"max_stretch", &S::max_stretch, "fit-rope: largest |fitted length / rope length − 1|"},
      {"max_walk_disagreement", &S::max_walk_disagreement,
       "fit-rope: largest distance along the fitted curve between where the walks from the two "
       "grippers put the same point (m); beyond it, which point is which is uncertain"},
  };
  return fields;
}

std::vector<std::string> weightNames() {
  std::vector<std::string> names;
  for (int id = 0; id < kObjectiveCount; ++id) {
    if (kObjectiveInDescent[id]) names.emplace_back(kObjectiveNames[id]);
  }
  return names;
}

std::string settingsReferenceMarkdown() {
  std::string md =
      "# Scene settings\n\n"
      "Generated from the field tables (`augment/scene_fields.cpp`); "
      "`tests/augment/settings_reference_test.cpp` fails when this file and the tables differ "
      "(`AUGSCOPE_UPDATE_DOCS=1` rewrites it). Every key is optional; the default is the "
      "struct's own. Units: metres and radians. The other scene keys are in "
      "[scenes/README.md](../scenes/README.md).\n\n"
      "| key | default | meaning |\n|---|---|---|\n";
  for (const std::string& name : weightNames()) {
    const int id = objectiveId(name);
    md += "| `weights." + name + "` | " + nlohmann::json(kDefaultWeights[id]).dump() +
          " | weight of L_" + name + " in the descent |\n";
  }
  md +=
      "| `solver.kind` | \"contact\" | `contact` (the contact-keeping solver) or `paper` (the "
      "paper's projected gradient descent) |\n";
  md += fieldsMarkdown("solver", solverFields());
  md += fieldsMarkdown("occupancy", occupancyFields());
  md += "| `valid.model` | none | a learned validity model file (`augscope learn-valid`) |\n";
  md += fieldsMarkdown("valid", validFields());
  md += fieldsMarkdown("acceptance", acceptanceFields());
  md += fieldsMarkdown("sdf", sdfFields());
  md += fieldsMarkdown("rope", ropeFields());
  md += fieldsMarkdown("robot", robotFields());
  md += fieldsMarkdown("transform_bounds", transformBoundsFields());
  md += fieldsMarkdown("fit", fitFields());
  return md;
}

}  // namespace augment
