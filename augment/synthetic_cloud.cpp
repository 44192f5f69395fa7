#include "augment/synthetic_cloud.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "augment/json_reader.h"
#include "augment/seeds.h"
#include "core/input_error.h"

namespace augment {

Points syntheticRopeCloud(const Points& rope, double radius, const SyntheticCloudOptions& o,
                          std::uint64_t seed) {
  AUGSCOPE_CHECK(rope.size() >= 2 && o.points > 0, "%zu rope points, %d cloud points", rope.size(),
                 o.points);
  Rng rng(seed);
  std::vector<double> s(rope.size(), 0.0);
  for (size_t i = 1; i < rope.size(); ++i) s[i] = s[i - 1] + (rope[i] - rope[i - 1]).norm();
  const double length = s.back();
  std::vector<std::pair<double, double>> gaps;
  for (int g = 0; g < o.gaps; ++g) {
    const double span = rng.uniform(0.5 * o.max_gap, o.max_gap);
    const double begin = rng.uniform(0.0, std::max(0.0, length - span));
    gaps.emplace_back(begin, begin + span);
  }
  const auto occluded = [&](double at) {
    for (const auto& [a, b] : gaps)
      if (at >= a && at <= b) return true;
    return false;
  };
  const int outliers = static_cast<int>(std::lround(o.outlier_share * o.points));
  Points cloud;
  cloud.reserve(o.points);
  while (static_cast<int>(cloud.size()) < o.points - outliers) {
    const double at = rng.uniform(0.0, length);
    const double angle = rng.uniform(0.0, 2 * M_PI);
    if (occluded(at)) continue;
    size_t seg = 0;
    while (seg + 2 < rope.size() && s[seg + 1] < at) ++seg;
    const double len = s[seg + 1] - s[seg];
    const double t = len > 0 ? std::clamp((at - s[seg]) / len, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d axis = (rope[seg + 1] - rope[seg]).normalized();
    const Eigen::Vector3d helper =
        std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d n1 = axis.cross(helper).normalized(), n2 = axis.cross(n1);
    const Eigen::Vector3d c = (1 - t) * rope[seg] + t * rope[seg + 1];
    const Eigen::Vector3d noise(rng.normal(), rng.normal(), rng.normal());
    cloud.push_back(c + radius * (std::cos(angle) * n1 + std::sin(angle) * n2) + o.noise * noise);
  }
  Eigen::Vector3d lo = rope[0], hi = rope[0];
  for (const Eigen::Vector3d& p : rope) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= o.outlier_margin;
  hi.array() += o.outlier_margin;
  for (int i = 0; i < outliers; ++i)
    cloud.emplace_back(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()),
                       rng.uniform(lo.z(), hi.z()));
  // Fisher-Yates with our own draws (std::shuffle's use of the engine is unspecified).
  for (size_t i = cloud.size(); i > 1; --i) {
    const size_t j = std::min(i - 1, static_cast<size_t>(rng.uniform01() * static_cast<double>(i)));
    std::swap(cloud[i - 1], cloud[j]);
  }
  return cloud;
}

std::filesystem::path writeSyntheticRawRecording(const Example& example,
                                                 const std::filesystem::path& example_file,
                                                 const std::filesystem::path& out_dir,
                                                 double radius,
                                                 const SyntheticCloudOptions& options,
                                                 std::uint64_t seed) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  nlohmann::json j = exampleToJson(example);
  const fs::path scene = fs::absolute(scenePathOf(example, example_file)).lexically_normal();
  j["scene"] = scene.lexically_relative(fs::absolute(out_dir).lexically_normal()).generic_string();
  const std::uint64_t base = splitmix64(seed ^ fnv1a64(example.name));
  for (size_t k = 0; k < example.states.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "_state_%03zu.pcd", k);
    const std::string file = example.name + name;
    writePcdPoints(syntheticRopeCloud(example.states[k].rope, radius, options,
                                      splitmix64(base ^ static_cast<std::uint64_t>(k))),
                   out_dir / file);
    j["states"][k]["rope"] = {{"cloud", file}};
  }
  const fs::path out = out_dir / (example.name + ".json");
  writeFileAtomically(out, j.dump(1) + "\n");
  return out;
}

void writePcdPoints(const Points& points, const std::filesystem::path& path) {
  std::string text = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\n";
  text += "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + std::to_string(points.size()) +
          "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points.size()) +
          "\nDATA ascii\n";
  char line[96];
  for (const Eigen::Vector3d& p : points) {
    // %.9g: a float's shortest exact decimal, so the file reads back to the same floats.
    std::snprintf(line, sizeof(line), "%.9g %.9g %.9g\n", static_cast<float>(p.x()),
                  static_cast<float>(p.y()), static_cast<float>(p.z()));
    text += line;
  }
  writeFileAtomically(path, text);
}

}  // namespace augment
