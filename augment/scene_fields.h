// The field tables of the scene's settings sections (settings_fields.h): the one place a key of
// solver, occupancy, valid, acceptance, sdf, rope, robot or transform_bounds is declared.
#pragma once

#include <span>
#include <string>

#include "augment/scene.h"
#include "augment/settings_fields.h"

namespace augment {

std::span<const Field<SolverSettings>> solverFields();  // without "kind" (an enum, read apart)
std::span<const Field<OccupancySettings>> occupancyFields();
std::span<const Field<ValidSettings>> validFields();  // without "model" (a path)
std::span<const Field<AcceptanceThresholds>> acceptanceFields();
std::span<const Field<SdfSettings>> sdfFields();
std::span<const Field<RopeSpec>> ropeFields();
std::span<const Field<RobotSettings>> robotFields();  // without urdf, base_pose, grippers
std::span<const Field<TransformBounds>> transformBoundsFields();
std::span<const Field<FitThresholds>> fitFields();

// The weights' keys: the objectives in the descent (every one but the target, whose weight is 1).
std::vector<std::string> weightNames();

// docs/settings.md: every key of the tables and the weights, with its default and meaning.
std::string settingsReferenceMarkdown();

}  // namespace augment
