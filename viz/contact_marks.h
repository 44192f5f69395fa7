// Contact marks: where a rope touches the environment and which way the touched face points, as
// the contact solver sees it (augment/contact_solver.h), for the figures.
//
// Conventions:
// - A rope point p is in contact when SDF(p) < θ = rope radius + contact margin (the occupancy
//   objective's rule). Its support normal is n = ∇SDF(p) / |∇SDF(p)|, and its mark sits on the
//   surface below it, at p − SDF(p) n (the SDF is a distance, so that is the nearest surface point
//   to first order).
// - The support class is decided by n · ẑ (z is up): a top face at n · ẑ ≥ kSupportCos (the face
//   holds the rope up), an underside at ≤ −kSupportCos, a side face in between. kSupportCos = 0.5
//   is the contact solver's kSupportChange: a change of class is a change it forbids.
#pragma once

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "augment/sdf.h"

namespace viz {

inline constexpr double kSupportCos = 0.5;

enum class Support { kTop, kSide, kUnder };
inline constexpr int kSupportCount = 3;

struct ContactMark {
  int state = 0, point = 0;   // which rope point
  Eigen::Vector3d surface_W;  // the mark, on the surface
  Eigen::Vector3d normal_W;   // unit support normal
  Support support = Support::kTop;
  bool gained = false;  // set by the caller: the original point was not in contact
};

Support supportOf(const Eigen::Vector3d& normal_W);
std::string_view supportLabel(Support support);  // "top face", "side face", "underside"
Eigen::Vector3f supportColor(Support support);

// The contact marks of ropes (one point list per state), in state and point order.
std::vector<ContactMark> contactMarks(const augment::SignedDistanceField& sdf,
                                      const std::vector<std::vector<Eigen::Vector3d>>& ropes,
                                      double threshold);

}  // namespace viz
