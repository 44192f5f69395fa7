// PointContribution: one moved point's share of an objective, for display: which point (an index
// into MovedPoints, see moved_points.h), why (its kind), and the direction gradient descent moves
// it (−g_q, the negative point gradient, unweighted, world frame, in the objective's cost units per
// metre). Objectives only report points that actually contribute, so the lists are sparse.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string_view>

namespace augment {

enum class ContributionKind : std::uint8_t {
  kAttract,           // occupancy: lost its contact, pulled back toward the surface
  kRepel,             // occupancy: newly in contact, pushed out
  kPenetration,       // occupancy guard: newly deeper inside than the tolerance, pushed out
  kBbox,              // outside the workspace bounds
  kDeltaMinDistance,  // the originally closest point, moved to restore its distance
  kRobot,  // IK: from the tool link to the rope point it holds (vector = target − tool)
};

std::string_view contributionKindName(ContributionKind kind);
std::optional<ContributionKind> contributionKindFromName(std::string_view name);

struct PointContribution {
  int point = 0;
  ContributionKind kind = ContributionKind::kAttract;
  Eigen::Vector3d vector = Eigen::Vector3d::Zero();
};

}  // namespace augment
