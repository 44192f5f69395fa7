// The legend of arrow groups that figures draw: one entry per group in its colour, and for
// occupancy one per kind of contribution (attract, repel, penetration), in their shades.
#pragma once

#include <vector>

#include "render/overlay.h"
#include "viz/contribution_arrows.h"

namespace viz {

std::vector<render::LegendEntry> groupLegend(const std::vector<ArrowGroup>& groups);

}  // namespace viz
