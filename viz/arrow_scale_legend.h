// What an arrow's length means, for the legend. Per kind of arrow a frame draws, one scale bar as
// long on screen as a round length at the arrows' median camera depth (in perspective a length has
// no single pixel size; that depth is where the arrows are), labelled with the value it stands for:
// - objective arrows, per point and rigid, are weighted cost gradients: cost per metre of motion
//   (contribution_arrows.h), so "5 cm = 0.42 cost/m";
// - robot arrows are IK errors in metres: "5 cm = 0.012 m IK error".
// The round length is the largest of 1, 2 or 5 × 10^k not above half the view's arrow length (5 cm
// by default), the same in every frame of a video and every panel of a figure.
#pragma once

#include <vector>

#include "render/camera.h"
#include "render/overlay.h"
#include "viz/contribution_arrows.h"

namespace viz {

// scales: metres of arrow per unit, by kind (FrameScene::arrowScales()); arrow_length: the view's
// (ViewOptions::arrow_length). Nothing when no arrow is in front of the camera.
std::vector<render::ScaleBar> arrowScaleBars(const std::vector<Arrow>& arrows,
                                             const ArrowScales& scales,
                                             const render::Camera& camera, double arrow_length);

// "5 cm", "2 mm", "1 m": a round length for a label.
std::string lengthText(double metres);

}  // namespace viz
