#include "augment/moved_points.h"

#include "core/input_error.h"

#include "augment/simd_points.h"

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

namespace {

// Rotation rows and offset of q = R p + offset, in locals.
struct PointTransform {
  double r[3][3];
  double o[3];
};

// R p + offset written out (Eigen's expression reloads R per point through the aliasing it cannot
// rule out). The sums are in Eigen's order, so the same bits as R * p + offset: rows 0 and 1 as
// one packet, (a0 + a1) + a2; row 2 by its scalar reduction, a0 + (a1 + a2).
void transformScalar(const PointTransform& T, const Eigen::Vector3d* in, Eigen::Vector3d* out,
                     size_t begin, size_t end) {
  for (size_t i = begin; i < end; ++i) {
    const double px = in[i].x(), py = in[i].y(), pz = in[i].z();
    out[i] = Eigen::Vector3d(T.r[0][0] * px + T.r[0][1] * py + T.r[0][2] * pz + T.o[0],
                             T.r[1][0] * px + T.r[1][1] * py + T.r[1][2] * pz + T.o[1],
                             T.r[2][0] * px + (T.r[2][1] * py + T.r[2][2] * pz) + T.o[2]);
  }
}

#if defined(__x86_64__)
// The same arithmetic, four points per step, regrouped per axis (simd_points.h).
[[gnu::target("avx2")]] size_t transformAvx2(const PointTransform& T, const Eigen::Vector3d* in,
                                             Eigen::Vector3d* out, size_t n) {
  const __m256d r00 = _mm256_set1_pd(T.r[0][0]), r01 = _mm256_set1_pd(T.r[0][1]),
                r02 = _mm256_set1_pd(T.r[0][2]);
  const __m256d r10 = _mm256_set1_pd(T.r[1][0]), r11 = _mm256_set1_pd(T.r[1][1]),
                r12 = _mm256_set1_pd(T.r[1][2]);
  const __m256d r20 = _mm256_set1_pd(T.r[2][0]), r21 = _mm256_set1_pd(T.r[2][1]),
                r22 = _mm256_set1_pd(T.r[2][2]);
  const __m256d o0 = _mm256_set1_pd(T.o[0]), o1 = _mm256_set1_pd(T.o[1]),
                o2 = _mm256_set1_pd(T.o[2]);
  const double* src = in[0].data();
  double* dst = out[0].data();
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d a = _mm256_loadu_pd(src + 3 * i), b = _mm256_loadu_pd(src + 3 * i + 4),
                  c = _mm256_loadu_pd(src + 3 * i + 8);
    const FourPoints p = toLanes(a, b, c);
    const __m256d x = p.x, y = p.y, z = p.z;
    const __m256d qx =
        _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(r00, x), _mm256_mul_pd(r01, y)),
                                    _mm256_mul_pd(r02, z)),
                      o0);
    const __m256d qy =
        _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(r10, x), _mm256_mul_pd(r11, y)),
                                    _mm256_mul_pd(r12, z)),
                      o1);
    const __m256d qz =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(r20, x),
                                    _mm256_add_pd(_mm256_mul_pd(r21, y), _mm256_mul_pd(r22, z))),
                      o2);
    fromLanes({qx, qy, qz}, dst + 3 * i);
  }
  return i;
}
#endif

}  // namespace

void TransformedPoints::set(const MovedPoints& m, const RigidTransform& x) {
  moved = &m;
  X = x;
  centroid = m.centroid + x.t;
  points.resize(m.points.size());
  const Eigen::Vector3d offset = m.centroid + x.t - x.R * m.centroid;
  PointTransform T;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.r[r][c] = x.R(r, c);
    T.o[r] = offset[r];
  }
  const size_t n = m.points.size();
  size_t done = 0;
#if defined(__x86_64__)
  if (cpuHasAvx2()) done = transformAvx2(T, m.points.data(), points.data(), n);
#endif
  transformScalar(T, m.points.data(), points.data(), done, n);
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
