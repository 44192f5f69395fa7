// Polylines (a rope's points in order): their length and arc-length resampling.
#pragma once

#include "augment/example.h"

namespace augment {

double polylineLength(const Points& polyline);

// Arc-length resampling of a polyline to n >= 2 points, the first and last kept exactly.
Points resampleByArcLength(const Points& polyline, int n);

}  // namespace augment
