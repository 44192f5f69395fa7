#include "viz/contact_marks.h"

namespace viz {

Support supportOf(const Eigen::Vector3d& normal_W) {
  const double up = normal_W.z();
  if (up >= kSupportCos) return Support::kTop;
  if (up <= -kSupportCos) return Support::kUnder;
  return Support::kSide;
}

std::string_view supportLabel(Support support) {
  switch (support) {
    case Support::kTop:
      return "contact: top face";
    case Support::kSide:
      return "contact: side face";
    case Support::kUnder:
      return "contact: underside";
  }
  return "?";
}

Eigen::Vector3f supportColor(Support support) {
  switch (support) {
    case Support::kTop:
      return {0.98f, 0.82f, 0.08f};  // yellow: supported from below
    case Support::kSide:
      return {0.88f, 0.25f, 0.78f};  // magenta: leaning on a wall
    case Support::kUnder:
      return {0.1f, 0.78f, 0.9f};  // cyan: pressed up against a ceiling
  }
  return {1, 1, 1};
}

std::vector<ContactMark> contactMarks(const augment::SignedDistanceField& sdf,
                                      const std::vector<std::vector<Eigen::Vector3d>>& ropes,
                                      double threshold) {
  std::vector<ContactMark> marks;
  for (size_t s = 0; s < ropes.size(); ++s) {
    for (size_t i = 0; i < ropes[s].size(); ++i) {
      const Eigen::Vector3d& p = ropes[s][i];
      Eigen::Vector3d g;
      const double d = sdf.value(p, &g);
      if (!(d < threshold) || g.norm() < 1e-9) continue;  // a flat spot has no normal to show
      ContactMark m;
      m.state = static_cast<int>(s);
      m.point = static_cast<int>(i);
      m.normal_W = g.normalized();
      m.surface_W = p - d * m.normal_W;
      m.support = supportOf(m.normal_W);
      marks.push_back(m);
    }
  }
  return marks;
}

}  // namespace viz
