// ExactCheck: the geometric part of the acceptance check, decided on the environment's exact
// geometry (EnvironmentGeometry, FCL) instead of the optimizer's SDF grid.
//
// - Tube penetration: the rope of every state is a chain of capsules of the rope's radius between
//   consecutive recorded points. Segment j of state s is newly penetrating when its tube depth
//   (environment_geometry.h) exceeds max(0, the original's depth of the same segment) + tolerance.
// - Occupancy: a densified rope point q is occupied when its exact signed distance is below
//   θ = rope radius + contact margin (the objective's rule, on exact geometry). A flip is a point
//   whose class differs from its original's (also decided exactly).
// - Both use the SDF grid only to skip work it can certify: the grid's interpolant is within
//   gridErrorBound(h) = (√3/2 + 1/2) h of the exact signed distance (sdf.h: trilinear
//   interpolation of exact values is off by at most √3/2 h, and buried faces can make a depth up
//   to h/2 too shallow), so a point whose grid value is farther than that from θ keeps the grid's
//   class, and a segment whose grid values at both ends exceed radius + allowed + L/2 + bound
//   cannot reach deeper than allowed.
#pragma once

#include <string>
#include <vector>

#include "augment/environment_geometry.h"
#include "augment/example.h"
#include "augment/moved_points.h"
#include "augment/objectives/occupancy.h"
#include "augment/sdf.h"

namespace augment {

inline double gridErrorBound(const SignedDistanceField& sdf) {
  return (0.8660254037844386 + 0.5) * sdf.resolution;
}

// What the original example has, computed once per example.
struct ExactReference {
  int segments_per_state = 0;
  std::vector<double> tube_depth;  // per state × segment (state-major), metres
  std::vector<char> occupied;      // per densified rope point (MovedPoints::dense order)
};

struct ExactSettings {
  double radius = 0.01;      // rope radius
  double threshold = 0.015;  // θ
  double tube_tolerance = 0.003;
};

ExactReference exactReference(const EnvironmentGeometry& env, const SignedDistanceField& sdf,
                              const Example& original, const MovedPoints& moved,
                              const ExactSettings& settings);

struct TubePenetration {
  int state = 0, segment = 0, part = -1;
  double depth = 0;    // metres (the tube's depth into the environment)
  double allowed = 0;  // metres
};

struct ExactCheckReport {
  OccupancyCounts occupancy;                  // flips by exact geometry (penetrations: segments)
  std::vector<TubePenetration> penetrations;  // newly penetrating segments, deepest first
  int exact_point_queries = 0;                // points the grid could not decide
  int exact_segment_queries = 0;              // segments the grid could not clear
};

// `augmented` has the original's state and point counts; q is its moved points (dense first).
ExactCheckReport exactCheck(const EnvironmentGeometry& env, const SignedDistanceField& sdf,
                            const ExactReference& reference, const Example& augmented,
                            const TransformedPoints& q, const ExactSettings& settings);

}  // namespace augment
