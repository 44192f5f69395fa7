// Colormap: a function from a scalar to an RGB colour in [0, 1], with the range it maps. Two kinds:
// kDiverging (RdBu-like, red for negative, white at exactly zero, blue for positive; symmetric
// about zero: t = 0.5 + 0.5 v / max(|min|, |max|), so equal |v| gives equal saturation on both
// sides) and kSequential (viridis-like, min -> dark purple, max -> yellow). Values outside the
// range clamp. Colours here are Eigen::Vector3f RGB in [0, 1], as in augment::SceneColors.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace render {

enum class ColormapKind { kDiverging, kSequential };

struct Colormap {
  ColormapKind kind = ColormapKind::kSequential;
  double min = 0.0, max = 1.0;

  Eigen::Vector3f operator()(double value) const;
  // The normalized position in [0, 1] of value along the colour ramp.
  double position(double value) const;
};

// Colour at position t in [0, 1] of a ramp (clamped).
Eigen::Vector3f rampColor(ColormapKind kind, double t);

// "#5555ff" or "5555ff" -> (1/3, 1/3, 1). Throws std::invalid_argument for anything else.
Eigen::Vector3f hexColor(const std::string& hex);
// Linear interpolation a + t (b - a) per channel (t clamped to [0, 1]).
Eigen::Vector3f lerpColor(const Eigen::Vector3f& a, const Eigen::Vector3f& b, double t);
// n colours evenly spaced from first to last (n == 1: first).
std::vector<Eigen::Vector3f> colorSequence(const Eigen::Vector3f& first,
                                           const Eigen::Vector3f& last, int n);

}  // namespace render
