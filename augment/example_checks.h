// What a recording must satisfy in its scene before anything is computed from it: finite is not
// enough (a rope point at 1e308 m is finite). Each failure is an core::InputError naming the file,
// the state and the value.
#pragma once

#include <filesystem>

#include "augment/example.h"
#include "augment/scene.h"

namespace augment {

class RobotModel;

// Largest |segment / h - 1| accepted, h = rope.length / (points - 1): the bundled recordings
// stretch at most 1%, fitted ones a few percent.
constexpr double kMaxSegmentStrain = 0.25;

// Checks, for every state (and action where it applies):
// - each rope segment is within kMaxSegmentStrain of h;
// - rope points, grippers and actions lie in the scene's SDF box grown by the rope's length (no
//   rope held in the workspace reaches farther);
// - with a robot, every joint value is within its URDF limits (1e-6 rad of slack for rounding).
void checkExampleFitsScene(const Example& example, const Scene& scene, const RobotModel* robot,
                           const std::filesystem::path& file);

}  // namespace augment
