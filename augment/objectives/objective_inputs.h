// What every objective is built from (its static make(), called by makeObjectives through the
// objective list): the scene (settings and thresholds), the environment's SDF and the original
// moved points of the example.
#pragma once

namespace augment {

struct Scene;
struct SignedDistanceField;
struct MovedPoints;

struct ObjectiveInputs {
  const Scene& scene;
  const SignedDistanceField& sdf;
  const MovedPoints& moved;
};

}  // namespace augment
