#include "viz/group_legend.h"

#include <string>

namespace viz {

std::vector<render::LegendEntry> groupLegend(const std::vector<ArrowGroup>& groups) {
  std::vector<render::LegendEntry> entries;
  for (ArrowGroup g : groups) {
    if (g == ArrowGroup::kOccupancy) {
      entries.push_back(
          {"occupancy: attract", contributionColor(augment::ContributionKind::kAttract)});
      entries.push_back({"occupancy: repel", contributionColor(augment::ContributionKind::kRepel)});
      entries.push_back(
          {"occupancy: penetration", contributionColor(augment::ContributionKind::kPenetration)});
    } else {
      entries.push_back({std::string(arrowGroupLabel(g)), arrowGroupColor(g)});
    }
  }
  return entries;
}

}  // namespace viz
