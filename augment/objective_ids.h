// The objectives of Problem (1) by id, expanded from objective_list.h: their ids, names (keys of
// the scene's weights, the trace and the figures), default weights (the paper's β₁…β₄; the
// target's weight is 1) and roles. objectives.h holds the objectives themselves; scene.h needs
// only this.
#pragma once

#include <array>
#include <string_view>

#include "augment/objective_list.h"

namespace augment {

enum ObjectiveId : int {
#define AUGMENT_OBJECTIVE_ID(Name, member, label, weight, in_descent, point_arrows) \
  k##Name##Objective,
  AUGMENT_OBJECTIVES(AUGMENT_OBJECTIVE_ID)
#undef AUGMENT_OBJECTIVE_ID
      kObjectiveCount
};

#define AUGMENT_OBJECTIVE_NAME(Name, member, label, weight, in_descent, point_arrows) #member,
inline constexpr std::array<std::string_view, kObjectiveCount> kObjectiveNames = {
    AUGMENT_OBJECTIVES(AUGMENT_OBJECTIVE_NAME)};
#undef AUGMENT_OBJECTIVE_NAME

#define AUGMENT_OBJECTIVE_LABEL(Name, member, label, weight, in_descent, point_arrows) label,
inline constexpr std::array<std::string_view, kObjectiveCount> kObjectiveLabels = {
    AUGMENT_OBJECTIVES(AUGMENT_OBJECTIVE_LABEL)};
#undef AUGMENT_OBJECTIVE_LABEL

// Indexed by ObjectiveId.
using ObjectiveWeights = std::array<double, kObjectiveCount>;
#define AUGMENT_OBJECTIVE_WEIGHT(Name, member, label, weight, in_descent, point_arrows) weight,
inline constexpr ObjectiveWeights kDefaultWeights = {AUGMENT_OBJECTIVES(AUGMENT_OBJECTIVE_WEIGHT)};
#undef AUGMENT_OBJECTIVE_WEIGHT

// Part of the inner gradient descent (every objective but the target).
#define AUGMENT_OBJECTIVE_IN_DESCENT(Name, member, label, weight, in_descent, point_arrows) \
  in_descent,
inline constexpr std::array<bool, kObjectiveCount> kObjectiveInDescent = {
    AUGMENT_OBJECTIVES(AUGMENT_OBJECTIVE_IN_DESCENT)};
#undef AUGMENT_OBJECTIVE_IN_DESCENT

// Drawn as per-point contributions (else as the rigid motion of its gradient).
#define AUGMENT_OBJECTIVE_POINT_ARROWS(Name, member, label, weight, in_descent, point_arrows) \
  point_arrows,
inline constexpr std::array<bool, kObjectiveCount> kObjectivePointArrows = {
    AUGMENT_OBJECTIVES(AUGMENT_OBJECTIVE_POINT_ARROWS)};
#undef AUGMENT_OBJECTIVE_POINT_ARROWS

// The id of a name of kObjectiveNames; -1 for another name.
constexpr int objectiveId(std::string_view name) {
  for (int id = 0; id < kObjectiveCount; ++id) {
    if (kObjectiveNames[id] == name) return id;
  }
  return -1;
}

}  // namespace augment
