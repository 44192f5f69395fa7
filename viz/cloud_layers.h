// What `--cloud` adds to a frame of a recording fitted by fit-rope (augment/recording_fit.h's
// RecordedFit): every state's depth-camera cloud as small points, moved by the frame's rigid
// transform as the rope is (an augmentation's cloud is where its sensor points would be), and the
// spans of the shown rope that the fit bridged, with no cloud point near, as an orange tube over
// the rope (fit-rope's figure uses the same colours).
#pragma once

#include <memory>
#include <vector>

#include "augment/recording_fit.h"
#include "augment/se3.h"
#include "render/layers.h"

namespace viz {

// Every state's points, grey. c: the run's centroid (X's pivot).
std::unique_ptr<render::PointsLayer> cloudLayer(const augment::RecordedFit& fit,
                                                const augment::RigidTransform& X,
                                                const Eigen::Vector3d& c);

// The occluded spans of every state on `rope` (the shown rope, per state), slightly thicker than
// the rope; null when the fit bridged nothing.
std::unique_ptr<render::TubeLayer> occludedLayer(const augment::RecordedFit& fit,
                                                 const std::vector<render::Points>& rope,
                                                 double radius);

// The part of a polyline between arc lengths a and b (metres from its first point), its ends
// interpolated; empty when the span misses the polyline.
render::Points polylineSpan(const render::Points& line, double a, double b);

}  // namespace viz
