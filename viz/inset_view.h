// The orthographic inset of the step and objectives layouts: a second, parallel view of the same
// frame in which the rope's relation to the surfaces under and beside it shows, because nothing is
// foreshortened and nothing between the viewer and the rope hides it (the near plane sits just in
// front of the rope, so the view is a section).
//
// Views, all framing the shown rope (every state) with a margin:
// - top: looking down (−z); the main camera's horizontal forward points up in the inset;
// - side: looking horizontally across the rope, perpendicular to its horizontal principal axis,
//   from the main camera's side; z up;
// - front: looking horizontally along the main camera's forward; z up;
// - auto: across the dominant contact normal, so that a contact's gap (or its absence) is seen
//   edge-on: side when top-face and underside contacts are the majority (a rope resting on a face
//   is seen lying on it), top when side-face contacts are (a rope against a wall is seen beside
//   it), top when the rope touches nothing. Contacts are contact_marks.h's, on the shown rope.
#pragma once

#include <string>
#include <vector>

#include "augment/sdf.h"
#include "render/camera.h"

namespace viz {

enum class InsetView { kOff, kAuto, kTop, kSide, kFront };
// "off", "auto", "top", "side" or "front"; throws core::InputError otherwise.
InsetView parseInsetView(const std::string& text);

struct InsetCamera {
  render::Camera camera;
  std::string label;  // e.g. "side, orthographic: 12 on faces" (auto: why this view)
};

// rope: the shown rope, one point list per state. threshold: the contact distance
// (contact_marks.h).
InsetCamera insetCamera(InsetView view, const std::vector<std::vector<Eigen::Vector3d>>& rope,
                        const augment::SignedDistanceField& sdf, double threshold,
                        const render::Camera& main, int width, int height);

}  // namespace viz
