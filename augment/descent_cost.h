// The weighted cost that the inner descent minimizes at one set of objective values: Σ β·cost over
// the objectives in the descent (objective_list.h), summed in list order.
#pragma once

#include "augment/objectives.h"

namespace augment {

inline double descentWeightedCost(const ObjectiveValues& values) {
  double total = 0;
  for (int id = 0; id < kObjectiveCount; ++id) {
    if (kObjectiveInDescent[id]) total += values[id].weighted;
  }
  return total;
}

}  // namespace augment
