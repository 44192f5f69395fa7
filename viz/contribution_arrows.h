// Contribution arrows: the adapter from the method's per-step numbers (trace.h) to plain arrows
// (origin, vector, colour) for render/'s ArrowsLayer. One group per objective plus the IK term and
// the total, each with one colour used everywhere (figures, legends, plots, video).
//
// What an arrow means ("displacement per unit descent step"):
// - per-point contributions (occupancy, bbox, delta_min_distance; robot at the IK step): β·(−g_q)
//   at the moved point, g_q the point's gradient (for robot: from the tool link to the held rope
//   point, metres);
// - rigid groups (target, valid, total): the motion the objective's weighted 6-D gradient asks of
//   the whole rope, −β(g_t + g_ω × (q − c')), sampled at every `rigid_stride`-th recorded rope
//   point of each state. Total is Σ β g over the descent objectives (what one descent step
//   follows).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "augment/moved_points.h"
#include "augment/objective_ids.h"
#include "augment/scene.h"
#include "augment/trace.h"

namespace viz {

// The objectives' groups first, in ObjectiveId order (augment/objective_list.h), then robot and
// total.
enum class ArrowGroup : int {
#define VIZ_OBJECTIVE_GROUP(Name, member, label, weight, in_descent, point_arrows) k##Name,
  AUGMENT_OBJECTIVES(VIZ_OBJECTIVE_GROUP)
#undef VIZ_OBJECTIVE_GROUP
      kRobot,
  kTotal
};
inline constexpr int kArrowGroupCount = augment::kObjectiveCount + 2;
inline constexpr std::array<std::string_view, kArrowGroupCount> kArrowGroupNames = [] {
  std::array<std::string_view, kArrowGroupCount> names{};
  for (int id = 0; id < augment::kObjectiveCount; ++id) names[id] = augment::kObjectiveNames[id];
  names[static_cast<int>(ArrowGroup::kRobot)] = "robot";
  names[static_cast<int>(ArrowGroup::kTotal)] = "total";
  return names;
}();
std::optional<ArrowGroup> arrowGroupFromName(std::string_view name);
std::string_view arrowGroupName(ArrowGroup group);
// Every group's name in order, joined by separator (last_separator before the last name).
std::string arrowGroupNamesText(std::string_view separator, std::string_view last_separator);
// Short labels for legends and panel titles (an objective's label in the list, "robot (IK)",
// "total").
std::string_view arrowGroupLabel(ArrowGroup group);
Eigen::Vector3f arrowGroupColor(ArrowGroup group);

enum ArrowKind : int { kPointArrows = 0, kRigidArrows = 1 };

struct Arrow {
  Eigen::Vector3d origin, vector;  // world frame; vector unscaled (see the header comment)
  ArrowGroup group = ArrowGroup::kTotal;
  ArrowKind kind = kPointArrows;
  Eigen::Vector3f color;  // the group's colour, or a shade of it (occupancy attract/repel/guard)
  int point = -1;         // the moved point (MovedPoints index) whose contribution it shows
};

// Shades within the occupancy group: attract (lost contact) is the group colour, repel (newly in
// contact) lighter, penetration (guard) darker.
Eigen::Vector3f contributionColor(augment::ContributionKind kind);

// The arrows of one step for the given groups. `q` are the moved points under step.X.
std::vector<Arrow> stepArrows(const augment::TraceStep& step, const augment::TransformedPoints& q,
                              const augment::ObjectiveWeights& weights,
                              const std::vector<ArrowGroup>& groups, int rigid_stride = 3);

// The weighted 6-D gradient whose motion field a rigid group draws at a step (total: the sum over
// the descent's objectives); zero for the per-point groups.
augment::Vector6d rigidGradient(const augment::TraceStep& step, ArrowGroup group,
                                const augment::ObjectiveWeights& weights);
// The groups drawn as per-point arrows (the objectives with point_arrows in the list, and robot)
// and the one a contribution kind belongs to; the rigid groups are the others (target, valid,
// total), in group order.
bool isPointGroup(ArrowGroup group);
std::vector<ArrowGroup> rigidGroups();
std::optional<ArrowGroup> groupOfContribution(augment::ContributionKind kind);

// Metres of arrow per unit vector so that the longest arrow of that kind in `arrows` is max_length
// long (1 if there are none or all are zero).
double arrowScale(const std::vector<Arrow>& arrows, ArrowKind kind, double max_length);
using ArrowScales = std::array<double, 2>;  // by ArrowKind
ArrowScales arrowScales(const std::vector<Arrow>& arrows, double max_length);

// The weighted cost of a group at a step (robot: L_robot, NaN before IK; total: Σ weighted over the
// descent objectives).
double groupCost(const augment::TraceStep& step, ArrowGroup group);

}  // namespace viz
