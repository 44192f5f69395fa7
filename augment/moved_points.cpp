#include "augment/moved_points.h"

#include "augment/input_error.h"

namespace augment {

MovedPointRef MovedPointLayout::ref(int index) const {
  AUGSCOPE_CHECK(index >= 0 && index < size(), "index %d of %d moved points", index, size());
  MovedPointRef r;
  if (index >= denseCount()) {
    r.kind = MovedPointRef::Kind::kGripper;
    r.state = (index - denseCount()) / 2;
    r.index = (index - denseCount()) % 2;
    return r;
  }
  r.state = index / densePerState();
  const int local = index % densePerState();
  r.index = local / points_per_segment;
  r.fraction = static_cast<double>(local % points_per_segment) / points_per_segment;
  return r;
}

MovedPoints collectMovedPoints(const Example& example, int points_per_segment) {
  AUGSCOPE_CHECK(points_per_segment >= 1, "points_per_segment %d", points_per_segment);
  AUGSCOPE_CHECK(!example.states.empty() && example.states[0].rope.size() >= 2,
                 "example %s has no rope", example.name.c_str());
  MovedPoints m;
  m.layout.states = static_cast<int>(example.states.size());
  m.layout.rope_points = static_cast<int>(example.states[0].rope.size());
  m.layout.points_per_segment = points_per_segment;
  m.points.reserve(m.layout.size());
  for (const State& state : example.states) {
    AUGSCOPE_CHECK(static_cast<int>(state.rope.size()) == m.layout.rope_points,
                   "rope sizes differ between states: %zu vs %d", state.rope.size(),
                   m.layout.rope_points);
    for (int a = 0; a + 1 < m.layout.rope_points; ++a) {
      for (int j = 0; j < points_per_segment; ++j) {
        const double f = static_cast<double>(j) / points_per_segment;
        m.points.push_back((1.0 - f) * state.rope[a] + f * state.rope[a + 1]);
      }
    }
    m.points.push_back(state.rope.back());
  }
  for (const State& state : example.states) {
    m.points.push_back(state.grippers[0]);
    m.points.push_back(state.grippers[1]);
  }
  AUGSCOPE_CHECK(static_cast<int>(m.points.size()) == m.layout.size(), "%zu points, layout %d",
                 m.points.size(), m.layout.size());
  for (int s = 0; s < m.layout.states; ++s) {
    for (int i = 0; i < m.layout.rope_points; ++i) m.rope.push_back(m.layout.ropeIndex(s, i));
    for (int k = 0; k < 2; ++k) m.grippers.push_back(m.layout.gripperIndex(s, k));
  }
  for (int i = 0; i < m.layout.denseCount(); ++i) m.dense.push_back(i);
  for (const Eigen::Vector3d& p : m.points) m.centroid += p;
  m.centroid /= static_cast<double>(m.points.size());
  return m;
}

void TransformedPoints::set(const MovedPoints& m, const RigidTransform& x) {
  moved = &m;
  X = x;
  centroid = m.centroid + x.t;
  points.resize(m.points.size());
  const Eigen::Vector3d offset = m.centroid + x.t - x.R * m.centroid;
  // R p + offset written out with R in locals (Eigen's expression reloads R per point through the
  // aliasing it cannot rule out). The sums are in Eigen's order, so the same bits as R * p +
  // offset: rows 0 and 1 as one packet, (a0 + a1) + a2; row 2 by its scalar reduction, a0 + (a1 +
  // a2).
  const Eigen::Matrix3d& R = x.R;
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2);
  const double r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
  const double r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  const double o0 = offset.x(), o1 = offset.y(), o2 = offset.z();
  const Eigen::Vector3d* in = m.points.data();
  Eigen::Vector3d* out = points.data();
  for (size_t i = 0, n = m.points.size(); i < n; ++i) {
    const double px = in[i].x(), py = in[i].y(), pz = in[i].z();
    out[i] =
        Eigen::Vector3d(r00 * px + r01 * py + r02 * pz + o0, r10 * px + r11 * py + r12 * pz + o1,
                        r20 * px + (r21 * py + r22 * pz) + o2);
  }
}

Example transformExample(const Example& example, const RigidTransform& X,
                         const Eigen::Vector3d& c) {
  Example out = example;
  for (State& state : out.states) {
    for (Eigen::Vector3d& p : state.rope) p = X.apply(p, c);
    for (Eigen::Vector3d& g : state.grippers) g = X.apply(g, c);
  }
  for (Action& action : out.actions) {
    for (Eigen::Vector3d& g : action.grippers) g = X.apply(g, c);
  }
  return out;
}

}  // namespace augment
