// Post-process edge smoothing of a single-sample image, after Lottes' FXAA (NVIDIA 2009), on the
// CPU. llvmpipe runs a shader's branches for every pixel of a block, so the early exit that makes
// FXAA cheap on a GPU saves nothing there; here only the few edge pixels pay for the edge walk.
//
// Each pixel's luma is compared with its four neighbours. Where the local contrast reaches
// max(kEdgeMin, kEdgeRelative · brightest), the edge's orientation comes from the 3×3 second
// differences, its two ends are searched along it half a pixel across, and the pixel is blended
// with its neighbour across the edge by how near it lies to the nearer end: a staircase becomes a
// ramp. A sub-pixel term also blends isolated one-pixel features toward their neighbourhood.
//
// Conventions: BGRA 8-bit, premultiplied (what blending over a cleared (0,0,0,0) buffer gives, and
// plain colour where alpha is 255). Luma is taken of the colour composited over `background` (RGB
// in [0, 1]), so an edge against a transparent background is found as it would be seen over that
// colour. Pixel centres are at integer coordinates. The image is smoothed in place; the same input
// gives the same bytes.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace render {

void smoothEdges(cv::Mat& bgra, const Eigen::Vector3f& background);

}  // namespace render
