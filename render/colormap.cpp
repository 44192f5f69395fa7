#include "render/colormap.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace render {
namespace {

// ColorBrewer RdBu (11 classes), red end first.
constexpr std::array<unsigned, 11> kRdBu = {0x67001f, 0xb2182b, 0xd6604d, 0xf4a582,
                                            0xfddbc7, 0xf7f7f7, 0xd1e5f0, 0x92c5de,
                                            0x4393c3, 0x2166ac, 0x053061};
// matplotlib viridis sampled at 10 evenly spaced positions.
constexpr std::array<unsigned, 10> kViridis = {0x440154, 0x482878, 0x3e4989, 0x31688e, 0x26828e,
                                               0x1f9e89, 0x35b779, 0x6ece58, 0xb5de2b, 0xfde725};

Eigen::Vector3f unpack(unsigned rgb) {
  return Eigen::Vector3f((rgb >> 16) & 0xff, (rgb >> 8) & 0xff, rgb & 0xff) / 255.0f;
}

template <std::size_t N>
Eigen::Vector3f sample(const std::array<unsigned, N>& stops, double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double x = t * (N - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), N - 2);
  return lerpColor(unpack(stops[i]), unpack(stops[i + 1]), x - static_cast<double>(i));
}

}  // namespace

Eigen::Vector3f rampColor(ColormapKind kind, double t) {
  if (kind == ColormapKind::kDiverging) {
    // Exactly white-grey at the centre, so zero is recognisable.
    if (t == 0.5) return unpack(kRdBu[5]);
    return sample(kRdBu, t);
  }
  return sample(kViridis, t);
}

double Colormap::position(double value) const {
  if (!std::isfinite(value)) return 0.5;
  if (kind == ColormapKind::kDiverging) {
    const double m = std::max(std::abs(min), std::abs(max));
    if (m <= 0) return 0.5;
    return std::clamp(0.5 + 0.5 * value / m, 0.0, 1.0);
  }
  if (max <= min) return 0.5;
  return std::clamp((value - min) / (max - min), 0.0, 1.0);
}

Eigen::Vector3f Colormap::operator()(double value) const {
  return rampColor(kind, position(value));
}

Eigen::Vector3f hexColor(const std::string& hex) {
  std::string s = hex;
  if (!s.empty() && s[0] == '#') s = s.substr(1);
  if (s.size() != 6 || !std::all_of(s.begin(), s.end(), [](char c) {
        return std::isxdigit(static_cast<unsigned char>(c)) != 0;
      })) {
    throw std::invalid_argument("colour \"" + hex + "\" is not #rrggbb");
  }
  return unpack(static_cast<unsigned>(std::stoul(s, nullptr, 16)));
}

Eigen::Vector3f lerpColor(const Eigen::Vector3f& a, const Eigen::Vector3f& b, double t) {
  const float s = static_cast<float>(std::clamp(t, 0.0, 1.0));
  return a + s * (b - a);
}

std::vector<Eigen::Vector3f> colorSequence(const Eigen::Vector3f& first,
                                           const Eigen::Vector3f& last, int n) {
  std::vector<Eigen::Vector3f> out;
  for (int i = 0; i < n; ++i)
    out.push_back(lerpColor(first, last, n > 1 ? double(i) / (n - 1) : 0));
  return out;
}

}  // namespace render
