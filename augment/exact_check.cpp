// ExactCheck: certified grid filters in front of the exact FCL queries (exact_check.h).
#include "augment/exact_check.h"

#include <algorithm>

namespace augment {

namespace {

// O(p) on exact geometry, deciding by the grid where its error bound allows.
bool occupied(const EnvironmentGeometry& env, const SignedDistanceField& sdf,
              const Eigen::Vector3d& p, double threshold, int* exact_queries) {
  const double grid = sdf.value(p);
  const double bound = gridErrorBound(sdf);
  if (grid > threshold + bound) return false;
  if (grid < threshold - bound) return true;
  ++*exact_queries;
  return env.within(p, threshold, /*surely_outside=*/grid > bound);
}

// Whether the grid certifies that the tube around a–b reaches no deeper than `allowed`.
bool gridClears(const SignedDistanceField& sdf, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                double radius, double allowed) {
  const double reach = radius - allowed + 0.5 * (b - a).norm() + gridErrorBound(sdf);
  return sdf.value(a) > reach && sdf.value(b) > reach;
}

}  // namespace

ExactReference exactReference(const EnvironmentGeometry& env, const SignedDistanceField& sdf,
                              const Example& original, const MovedPoints& moved,
                              const ExactSettings& settings) {
  ExactReference ref;
  const int points = static_cast<int>(original.states.front().rope.size());
  ref.segments_per_state = points - 1;
  for (const State& state : original.states) {
    for (int j = 0; j + 1 < points; ++j) {
      const Eigen::Vector3d &a = state.rope[j], &b = state.rope[j + 1];
      // Far segments need no exact depth: anything below zero allows the same.
      ref.tube_depth.push_back(gridClears(sdf, a, b, settings.radius, 0.0)
                                   ? -1.0
                                   : env.tubeDepth(a, b, settings.radius).distance);
    }
  }
  int unused = 0;
  for (int i : moved.dense) {
    ref.occupied.push_back(occupied(env, sdf, moved.points[i], settings.threshold, &unused));
  }
  return ref;
}

ExactCheckReport exactCheck(const EnvironmentGeometry& env, const SignedDistanceField& sdf,
                            const ExactReference& reference, const Example& augmented,
                            const TransformedPoints& q, const ExactSettings& settings) {
  ExactCheckReport report;
  const std::vector<int>& dense = q.moved->dense;
  for (size_t k = 0; k < dense.size(); ++k) {
    const bool now =
        occupied(env, sdf, q.points[dense[k]], settings.threshold, &report.exact_point_queries);
    const bool was = reference.occupied[k] != 0;
    if (was && !now) ++report.occupancy.lost;
    if (!was && now) ++report.occupancy.gained;
  }
  for (size_t s = 0; s < augmented.states.size(); ++s) {
    const Points& rope = augmented.states[s].rope;
    for (int j = 0; j < reference.segments_per_state; ++j) {
      const double original = reference.tube_depth[s * reference.segments_per_state + j];
      const double allowed = std::max(0.0, original) + settings.tube_tolerance;
      const Eigen::Vector3d &a = rope[j], &b = rope[j + 1];
      if (gridClears(sdf, a, b, settings.radius, allowed)) continue;
      ++report.exact_segment_queries;
      if (env.tubeWithin(a, b, settings.radius, allowed)) continue;
      const GeometryHit hit = env.tubeDepth(a, b, settings.radius);
      report.penetrations.push_back({static_cast<int>(s), j, hit.part, hit.distance, allowed});
    }
  }
  std::sort(report.penetrations.begin(), report.penetrations.end(),
            [](const TubePenetration& a, const TubePenetration& b) {
              return a.depth - a.allowed > b.depth - b.allowed;
            });
  report.occupancy.penetrations = static_cast<int>(report.penetrations.size());
  return report;
}

}  // namespace augment
