#include "viz/contribution_arrows.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "augment/descent_cost.h"
#include "augment/objectives.h"
#include "render/colormap.h"

namespace viz {
namespace {

using augment::ContributionKind;

std::optional<ArrowGroup> groupOfKind(ContributionKind kind) {
  switch (kind) {
    case ContributionKind::kAttract:
    case ContributionKind::kRepel:
    case ContributionKind::kPenetration:
      return ArrowGroup::kOccupancy;
    case ContributionKind::kBbox:
      return ArrowGroup::kBbox;
    case ContributionKind::kDeltaMinDistance:
      return ArrowGroup::kDeltaMinDistance;
    case ContributionKind::kRobot:
      return ArrowGroup::kRobot;
  }
  return std::nullopt;
}

// The first groups are the objectives, in ObjectiveId order; robot and total weigh 1.
double groupWeight(ArrowGroup group, const augment::ObjectiveWeights& w) {
  const int g = static_cast<int>(group);
  return g < augment::kObjectiveCount ? w[g] : 1.0;
}

// The objective behind a rigid group's gradient, or nothing for robot and total.
std::optional<augment::ObjectiveId> objectiveOf(ArrowGroup group) {
  const int g = static_cast<int>(group);
  if (g >= augment::kObjectiveCount) return std::nullopt;
  return static_cast<augment::ObjectiveId>(g);
}

bool contains(const std::vector<ArrowGroup>& groups, ArrowGroup g) {
  return std::find(groups.begin(), groups.end(), g) != groups.end();
}

}  // namespace

std::optional<ArrowGroup> arrowGroupFromName(std::string_view name) {
  for (int i = 0; i < kArrowGroupCount; ++i) {
    if (kArrowGroupNames[i] == name) return static_cast<ArrowGroup>(i);
  }
  return std::nullopt;
}

std::string_view arrowGroupName(ArrowGroup group) {
  return kArrowGroupNames[static_cast<int>(group)];
}

std::string arrowGroupNamesText(std::string_view separator, std::string_view last_separator) {
  std::string text;
  for (int g = 0; g < kArrowGroupCount; ++g) {
    if (g > 0) text += g + 1 == kArrowGroupCount ? last_separator : separator;
    text += kArrowGroupNames[g];
  }
  return text;
}

std::string_view arrowGroupLabel(ArrowGroup group) {
  if (const std::optional<augment::ObjectiveId> id = objectiveOf(group)) {
    return augment::kObjectiveLabels[*id];
  }
  return group == ArrowGroup::kRobot ? "robot (IK)" : "total";
}

Eigen::Vector3f arrowGroupColor(ArrowGroup group) {
  // Tableau-like hues, chosen away from the rope's blues, the environment's brown and the
  // grippers' green.
  switch (group) {
    case ArrowGroup::kTarget:
      return render::hexColor("#7f7f7f");  // grey (the target ghost is the rope's colour)
    case ArrowGroup::kBbox:
      return render::hexColor("#ff7f0e");  // orange
    case ArrowGroup::kValid:
      return render::hexColor("#9467bd");  // purple
    case ArrowGroup::kOccupancy:
      return render::hexColor("#d62728");  // red
    case ArrowGroup::kDeltaMinDistance:
      return render::hexColor("#17becf");  // cyan
    case ArrowGroup::kRobot:
      return render::hexColor("#e377c2");  // pink
    case ArrowGroup::kTotal:
      return render::hexColor("#111111");  // black
    default:
      return render::hexColor("#bcbd22");  // olive: an objective without a colour of its own
  }
}

Eigen::Vector3f contributionColor(ContributionKind kind) {
  switch (kind) {
    case ContributionKind::kRepel:
      return render::hexColor("#ff9896");
    case ContributionKind::kPenetration:
      return render::hexColor("#7b0000");
    default:
      return arrowGroupColor(groupOfKind(kind).value_or(ArrowGroup::kTotal));
  }
}

std::vector<Arrow> stepArrows(const augment::TraceStep& step, const augment::TransformedPoints& q,
                              const augment::ObjectiveWeights& weights,
                              const std::vector<ArrowGroup>& groups, int rigid_stride) {
  std::vector<Arrow> arrows;
  for (const augment::PointContribution& c : step.contributions) {
    const std::optional<ArrowGroup> group = groupOfKind(c.kind);
    if (!group || !contains(groups, *group)) continue;
    const Eigen::Vector3d v = groupWeight(*group, weights) * c.vector;
    const Eigen::Vector3d& at = q.points[c.point];
    // Robot: from the tool link (at − v) to the held rope point.
    const Eigen::Vector3d origin = *group == ArrowGroup::kRobot ? Eigen::Vector3d(at - v) : at;
    arrows.push_back({origin, v, *group, kPointArrows, contributionColor(c.kind), c.point});
  }

  // Rigid groups: the motion field of a weighted 6-D gradient, on a subset of the rope.
  const augment::MovedPointLayout& layout = q.moved->layout;
  for (ArrowGroup group : rigidGroups()) {
    if (!contains(groups, group)) continue;
    const augment::Vector6d weighted_gradient = rigidGradient(step, group, weights);
    if (weighted_gradient.squaredNorm() == 0) continue;
    for (int s = 0; s < layout.states; ++s) {
      for (int i = 0; i < layout.rope_points; i += std::max(1, rigid_stride)) {
        const int point = layout.ropeIndex(s, i);
        const Eigen::Vector3d& p = q.points[point];
        const Eigen::Vector3d v =
            -(weighted_gradient.head<3>() + weighted_gradient.tail<3>().cross(p - q.centroid));
        arrows.push_back({p, v, group, kRigidArrows, arrowGroupColor(group), point});
      }
    }
  }
  return arrows;
}

augment::Vector6d rigidGradient(const augment::TraceStep& step, ArrowGroup group,
                                const augment::ObjectiveWeights& weights) {
  augment::Vector6d total = augment::Vector6d::Zero();
  if (isPointGroup(group)) return total;
  if (const std::optional<augment::ObjectiveId> id = objectiveOf(group)) {
    return weights[*id] * step.objectives[*id].gradient;
  }
  for (int id = 0; id < augment::kObjectiveCount; ++id) {
    if (augment::kObjectiveInDescent[id]) total += weights[id] * step.objectives[id].gradient;
  }
  return total;
}

bool isPointGroup(ArrowGroup group) {
  if (group == ArrowGroup::kRobot) return true;
  const std::optional<augment::ObjectiveId> id = objectiveOf(group);
  return id && augment::kObjectivePointArrows[*id];
}

std::vector<ArrowGroup> rigidGroups() {
  std::vector<ArrowGroup> groups;
  for (int g = 0; g < kArrowGroupCount; ++g) {
    if (!isPointGroup(static_cast<ArrowGroup>(g))) groups.push_back(static_cast<ArrowGroup>(g));
  }
  return groups;
}

std::optional<ArrowGroup> groupOfContribution(augment::ContributionKind kind) {
  return groupOfKind(kind);
}

double arrowScale(const std::vector<Arrow>& arrows, ArrowKind kind, double max_length) {
  double longest = 0;
  for (const Arrow& a : arrows) {
    if (a.kind == kind) longest = std::max(longest, a.vector.norm());
  }
  return longest > 0 ? max_length / longest : 1.0;
}

ArrowScales arrowScales(const std::vector<Arrow>& arrows, double max_length) {
  return {arrowScale(arrows, kPointArrows, max_length),
          arrowScale(arrows, kRigidArrows, max_length)};
}

double groupCost(const augment::TraceStep& step, ArrowGroup group) {
  if (group == ArrowGroup::kRobot) return step.robot_cost;
  if (group == ArrowGroup::kTotal) return augment::descentWeightedCost(step.objectives);
  return step.objectives[*objectiveOf(group)].weighted;
}

}  // namespace viz
