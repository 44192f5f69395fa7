// Evaluation: how valid, relevant and diverse augmentations are (the paper's three criteria),
// measured rather than trusted. Pure functions of examples, the scene's SDF and the rope simulator.
//
// Conventions:
// - Validity by re-simulation: the rope simulator starts from the example's first state and moves
//   the grippers along its actions, chained (each action starts where the simulated rope ended).
//   The error of later state k is the distance between simulated and recorded rope point i;
//   `mean` averages over all points of all later states, `max` is the largest of them (metres).
//   The bundled recordings were made by the same simulator, so an original's error is the
//   simulator's floor (0 up to the 1e-9 rounding of the JSON numbers).
// - Relevance, against the original example, over all states: a point is in contact when
//   SDF(p) < rope radius + contact margin (the scene's occupancy rule). contact_kept is the share
//   of originally-in-contact points that still are (NaN when none were); delta_min_distance is
//   |min_i SDF(p̃_i) − min_i SDF(p_i)| averaged over states (metres); in_workspace is the share of
//   rope points inside the workspace box.
// - Diversity, over a set of augmentations: the standard deviation of each tangent coordinate
//   ξ = [t; ω] of the final transforms (se3.h); the covered share of [T−, T+] (each axis cut into
//   kTransformBins equal bins, the share of bins hit, averaged over the six axes); and the covered
//   share of the workspace seen from above (kMapCell square cells over the box's x-y extent hit by
//   any rope point of any state).
// - Intervals: every summary metric is a statistic of the set of scored examples; its 95% interval
//   is the 2.5 and 97.5 percentiles of that statistic over `bootstrap` resamples (with
//   replacement) drawn from Rng(seed), so a fixed seed gives fixed numbers.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "augment/example.h"
#include "augment/rope_sim.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "augment/se3.h"

namespace augment {

struct ResimulationError {
  double mean = 0;      // metres
  double max = 0;       // metres
  bool settled = true;  // every action's rope came to rest before the settle limit
};

// Re-simulates an example (see the header comment). Needs states.size() − 1 actions.
ResimulationError resimulationError(const SignedDistanceField& sdf, const RopeSimSettings& settings,
                                    const std::array<int, 2>& held, const Example& example);

struct RelevanceRule {
  double contact_distance = 0.015;  // rope radius + contact margin
  Aabb workspace;
};
RelevanceRule relevanceRule(const Scene& scene);

struct Relevance {
  double contact_kept = std::numeric_limits<double>::quiet_NaN();
  int original_contacts = 0;
  double delta_min_distance = 0;  // metres
  double in_workspace = 1;        // share of points
};

// The augmented example must have the original's state and point counts.
Relevance relevance(const SignedDistanceField& sdf, const RelevanceRule& rule,
                    const Example& original, const Example& augmented);

// One scored example: an original ("none") or an augmentation of one of the methods.
struct ScoredExample {
  std::string method;   // "none", "gaussian", "paper", "contact", or either + "+learned"
  std::string run;      // the augmentations.json it came from ("" for none: the recording)
  std::string example;  // the recording's name
  int index = -1;       // augmentation index in its run (-1 for none)
  bool accepted = true;
  bool used = true;  // enters the metrics: accepted, or every augmentation when asked for
  Vector6d tangent = Vector6d::Zero();  // of the final transform
  ResimulationError resim;
  Relevance relevance;
  std::vector<Points> ropes;  // every state's rope, for the map
};

inline constexpr int kTransformBins = 10;
inline constexpr double kMapCell = 0.05;  // metres
// Re-simulation error above which an example counts as physically impossible: the classifier's
// is_close threshold of the original work (5 cm).
inline constexpr double kImpossibleError = 0.05;

struct Interval {
  double value = 0;  // the statistic on the whole set
  double lo = 0, hi = 0;
  int n = 0;  // examples that entered it
};

// The metrics of a summary, in table order.
enum Metric : int {
  kAcceptedShare,
  kResimMean,
  kResimMax,
  kImpossibleShare,
  kContactKept,
  kDeltaMinDistance,
  kInWorkspace,
  kSpreadTx,
  kSpreadTy,
  kSpreadTz,
  kSpreadRx,
  kSpreadRy,
  kSpreadRz,
  kTransformCoverage,
  kMapCoverage,
  kMetricCount
};
struct MetricInfo {
  std::string_view key;    // CSV/JSON column
  std::string_view title;  // table header
  std::string_view unit;   // "m", "rad", "share"
};
extern const std::array<MetricInfo, kMetricCount> kMetrics;

struct MethodSummary {
  std::string method;
  int total = 0;     // examples scored (all augmentations, accepted or not)
  int accepted = 0;  // of which accepted
  int used = 0;      // of which used: every metric but kAcceptedShare is over these
  std::array<Interval, kMetricCount> metrics;
};

struct SummaryOptions {
  TransformBounds bounds;
  Aabb workspace;
  int bootstrap = 1000;
  std::uint64_t seed = 0;
};

// Summarizes the examples of one method (all of `examples` must have it).
MethodSummary summarize(const std::vector<const ScoredExample*>& examples,
                        const SummaryOptions& options);

// The share of [T−, T+] covered by these tangents, and of the workspace's top view by these ropes.
double transformCoverage(const std::vector<const Vector6d*>& tangents, const TransformBounds& b);
double mapCoverage(const std::vector<const std::vector<Points>*>& ropes, const Aabb& workspace);

}  // namespace augment
