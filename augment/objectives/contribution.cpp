#include "augment/objectives/contribution.h"

#include <array>
#include <utility>

namespace augment {

namespace {
constexpr std::array<std::pair<ContributionKind, std::string_view>, 6> kKindNames = {{
    {ContributionKind::kAttract, "attract"},
    {ContributionKind::kRepel, "repel"},
    {ContributionKind::kPenetration, "penetration"},
    {ContributionKind::kBbox, "bbox"},
    {ContributionKind::kDeltaMinDistance, "delta_min_distance"},
    {ContributionKind::kRobot, "robot"},
}};
}  // namespace

std::string_view contributionKindName(ContributionKind kind) {
  for (const auto& [k, name] : kKindNames) {
    if (k == kind) return name;
  }
  return "unknown";
}

std::optional<ContributionKind> contributionKindFromName(std::string_view name) {
  for (const auto& [k, n] : kKindNames) {
    if (n == name) return k;
  }
  return std::nullopt;
}

}  // namespace augment
