// The objectives of Problem (1) by id: their names (keys of the scene's weights, the trace and
// the figures) and default weights (the paper's β₁…β₄; the target's weight is 1). objectives.h
// holds the objectives themselves; scene.h needs only this.
#pragma once

#include <array>
#include <string_view>

namespace augment {

enum ObjectiveId : int {
  kTargetObjective,
  kBboxObjective,
  kValidObjective,
  kOccupancyObjective,
  kDeltaMinDistanceObjective,
  kObjectiveCount
};
inline constexpr std::array<std::string_view, kObjectiveCount> kObjectiveNames = {
    "target", "bbox", "valid", "occupancy", "delta_min_distance"};

// Indexed by ObjectiveId.
using ObjectiveWeights = std::array<double, kObjectiveCount>;
inline constexpr ObjectiveWeights kDefaultWeights = {1.0, 0.05, 1.0, 1.0, 0.1};

// The id of a name of kObjectiveNames; -1 for another name.
constexpr int objectiveId(std::string_view name) {
  for (int id = 0; id < kObjectiveCount; ++id) {
    if (kObjectiveNames[id] == name) return id;
  }
  return -1;
}

}  // namespace augment
