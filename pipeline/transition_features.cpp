#include "pipeline/transition_features.h"

namespace pipeline {

int transitionFeatureCount(int rope_points) {
  return 3 * rope_points + 12 + 4 * rope_points;
}

Eigen::VectorXf transitionFeatures(const augment::Example& example,
                                   const augment::SignedDistanceField& sdf) {
  const augment::State& s = example.states.front();
  const augment::Action& a = example.actions.front();
  const int n = int(s.rope.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : s.rope) centroid += p;
  centroid /= double(n);
  Eigen::VectorXf f(transitionFeatureCount(n));
  int at = 0;
  auto put = [&](const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) f[at++] = float(v[k]);
  };
  for (const Eigen::Vector3d& p : s.rope) put(p - centroid);
  for (int k = 0; k < 2; ++k) put(s.grippers[k] - centroid);
  for (int k = 0; k < 2; ++k) put(a.grippers[k] - s.grippers[k]);
  std::vector<Eigen::Vector3d> gradients(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) f[at++] = float(sdf.value(s.rope[size_t(i)], &gradients[size_t(i)]));
  for (const Eigen::Vector3d& g : gradients) put(g);
  return f;
}

}  // namespace pipeline
