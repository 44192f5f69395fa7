#include "augment/rope_fit.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

#include "augment/polyline.h"
#include "augment/rope_sim.h"
#include "augment/text_format.h"
#include "core/input_error.h"

namespace augment {
namespace {

using Eigen::Vector3d;

// The point of segment [a, b] nearest q, as the parameter t in [0, 1].
double projectOnSegment(const Vector3d& q, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0) return 0;
  return std::clamp((q - a).dot(ab) / len2, 0.0, 1.0);
}

struct Projection {
  int segment = 0;  // the segment (segment, segment + 1)
  double t = 0;
  double distance = 0;
};

// The nearest segment of the chain to q: the two segments beside the nearest node (a chain whose
// nodes are closer together than the tube's width has its nearest segment there).
// `near` >= 0: only the nodes within kLocalSearch of node `near` are searched.
constexpr int kLocalSearch = 2;

Projection project(const Points& chain, const Vector3d& q, int near = -1) {
  const int m = static_cast<int>(chain.size());
  int nearest = 0;
  double best = INFINITY;
  const int lo = near < 0 ? 0 : std::max(0, near - kLocalSearch);
  const int hi = near < 0 ? m : std::min(m, near + kLocalSearch + 1);
  for (int j = lo; j < hi; ++j) {
    const double d2 = (chain[j] - q).squaredNorm();
    if (d2 < best) {
      best = d2;
      nearest = j;
    }
  }
  Projection out;
  out.distance = INFINITY;
  for (int s = std::max(0, nearest - 1); s <= std::min(m - 2, nearest); ++s) {
    const double t = projectOnSegment(q, chain[s], chain[s + 1]);
    const double d = ((1 - t) * chain[s] + t * chain[s + 1] - q).norm();
    if (d < out.distance) out = {s, t, d};
  }
  return out;
}

// Skeleton nodes: voxel centroids (std::map: a fixed order), then two contraction rounds.
Points skeleton(const Points& cloud, const RopeFitOptions& o) {
  std::map<std::tuple<long, long, long>, std::pair<Vector3d, int>> voxels;
  for (const Vector3d& p : cloud) {
    const auto key = std::make_tuple(static_cast<long>(std::floor(p.x() / o.skeleton_voxel)),
                                     static_cast<long>(std::floor(p.y() / o.skeleton_voxel)),
                                     static_cast<long>(std::floor(p.z() / o.skeleton_voxel)));
    auto& [sum, count] = voxels[key];
    if (count == 0) sum.setZero();
    sum += p;
    ++count;
  }
  Points nodes;
  nodes.reserve(voxels.size());
  for (const auto& [key, value] : voxels) nodes.push_back(value.first / value.second);
  const double r2 = o.contraction_radius * o.contraction_radius;
  for (int round = 0; round < 2; ++round) {
    Points moved(nodes.size());
    for (size_t n = 0; n < nodes.size(); ++n) {
      Vector3d sum = Vector3d::Zero();
      int count = 0;
      for (const Vector3d& p : cloud)
        if ((p - nodes[n]).squaredNorm() <= r2) {
          sum += p;
          ++count;
        }
      moved[n] = count > 0 ? Vector3d(sum / count) : nodes[n];
    }
    nodes = std::move(moved);
  }
  // Contraction gathers the nodes of one cross-section: merge those within a voxel again.
  std::map<std::tuple<long, long, long>, std::pair<Vector3d, int>> merged;
  const double cell = o.node_spacing;
  for (const Vector3d& p : nodes) {
    const auto key = std::make_tuple(static_cast<long>(std::floor(p.x() / cell)),
                                     static_cast<long>(std::floor(p.y() / cell)),
                                     static_cast<long>(std::floor(p.z() / cell)));
    auto& [sum, count] = merged[key];
    if (count == 0) sum.setZero();
    sum += p;
    ++count;
  }
  nodes.clear();
  for (const auto& [key, value] : merged) nodes.push_back(value.first / value.second);
  return nodes;
}

// The shortest path from the left gripper through every node to the right gripper, approximately
// (the rope's order: nodes along the rope are closer together than across a bend or a gap, and a
// path that skips a loop must come back for it). Farthest insertion builds it, then 2-opt
// reverses sub-paths while that shortens it, the grippers fixed at both ends.
Points orderedPath(const Points& nodes, const std::array<Vector3d, 2>& grippers) {
  Points p{grippers[0]};
  p.insert(p.end(), nodes.begin(), nodes.end());
  p.push_back(grippers[1]);
  const int n = static_cast<int>(p.size());
  // The insertion and the or-opt moves ask for the same distances O(n³) times: a table.
  std::vector<double> table(static_cast<size_t>(n) * n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) table[static_cast<size_t>(a) * n + b] = (p[a] - p[b]).norm();
  const auto d = [&](int a, int b) { return table[static_cast<size_t>(a) * n + b]; };
  std::vector<int> order{0, n - 1};
  std::vector<double> to_path(n, INFINITY);  // distance of each node to the nodes in the path
  std::vector<bool> in(n, false);
  in[0] = in[n - 1] = true;
  for (int i = 1; i + 1 < n; ++i) to_path[i] = std::min(d(i, 0), d(i, n - 1));
  for (int added = 2; added < n; ++added) {
    int far = -1;
    for (int i = 1; i + 1 < n; ++i)
      if (!in[i] && (far < 0 || to_path[i] > to_path[far])) far = i;
    int at = 1;
    double best = INFINITY;
    for (size_t k = 1; k < order.size(); ++k) {
      const double cost = d(order[k - 1], far) + d(far, order[k]) - d(order[k - 1], order[k]);
      if (cost < best) {
        best = cost;
        at = static_cast<int>(k);
      }
    }
    order.insert(order.begin() + at, far);
    in[far] = true;
    for (int i = 1; i + 1 < n; ++i)
      if (!in[i]) to_path[i] = std::min(to_path[i], d(i, far));
  }
  // 2-opt (reverse order[i..j]) and or-opt (move order[i..j], either way round, between two
  // other neighbours) while either shortens the path; the ends stay fixed.
  constexpr double kGain = 1e-12;
  for (bool improved = true; improved;) {
    improved = false;
    for (int i = 1; i + 1 < n; ++i)
      for (int j = i + 1; j + 1 < n; ++j) {
        const int a = order[i - 1], b = order[i], c = order[j], e = order[j + 1];
        if (d(a, c) + d(b, e) < d(a, b) + d(c, e) - kGain) {
          std::reverse(order.begin() + i, order.begin() + j + 1);
          improved = true;
        }
      }
    for (int i = 1; i + 1 < n && !improved; ++i)
      for (int j = i; j + 1 < n && !improved; ++j) {
        const int a = order[i - 1], b = order[i], c = order[j], e = order[j + 1];
        const double removed = d(a, b) + d(c, e) - d(a, e);
        for (int k = 1; k < n && !improved; ++k) {
          if (k >= i && k <= j + 1) continue;  // the gap (order[k-1], order[k]) outside [i, j]
          const int u = order[k - 1], v = order[k];
          const double forward = d(u, b) + d(c, v) - d(u, v);
          const double backward = d(u, c) + d(b, v) - d(u, v);
          if (std::min(forward, backward) < removed - kGain) {
            std::vector<int> segment(order.begin() + i, order.begin() + j + 1);
            if (backward < forward) std::reverse(segment.begin(), segment.end());
            std::vector<int> rest(order.begin(), order.begin() + i);
            rest.insert(rest.end(), order.begin() + j + 1, order.end());
            const int at = k < i ? k : k - (j - i + 1);
            rest.insert(rest.begin() + at, segment.begin(), segment.end());
            order = std::move(rest);
            improved = true;
          }
        }
      }
  }
  Points path;
  for (const int i : order) path.push_back(p[i]);
  return path;
}

// Moves the chain's interior nodes that lie closer to the environment than the rope's radius out
// along the field's gradient, to the radius (see the header, step 2).
void keepOutOfEnvironment(Points& chain, const RopeFitInput& in) {
  if (in.environment == nullptr) return;
  for (size_t j = 1; j + 1 < chain.size(); ++j) {
    Vector3d gradient;
    const double d = in.environment->value(chain[j], &gradient);
    const double norm = gradient.norm();
    if (d < in.radius && norm > 1e-9) chain[j] += ((in.radius - d) / norm) * gradient;
  }
}

// Refines a chain of m nodes (ends at the grippers) against the cloud; see the header.
void refine(Points& chain, const Points& cloud, const RopeFitInput& in, const RopeFitOptions& o) {
  const int m = static_cast<int>(chain.size());
  const double cutoff = in.radius + o.trim;
  Eigen::MatrixXd A(m, m);
  Eigen::MatrixXd b(m, 3);
  std::vector<int> nearest(cloud.size(), 0);
  for (int iteration = 0; iteration < o.iterations; ++iteration) {
    A.setZero();
    b.setZero();
    int used = 0;
    for (size_t i = 0; i < cloud.size(); ++i) {
      const Vector3d& q = cloud[i];
      // After the first pass each point looks near its last segment: the chain moves little
      // from one pass to the next.
      const Projection p = project(chain, q, iteration == 0 ? -1 : nearest[i]);
      nearest[i] = p.segment;
      if (p.distance > cutoff) continue;
      const int a = p.segment;
      const double u = 1 - p.t, t = p.t;
      A(a, a) += u * u;
      A(a, a + 1) += u * t;
      A(a + 1, a) += u * t;
      A(a + 1, a + 1) += t * t;
      b.row(a) += u * q.transpose();
      b.row(a + 1) += t * q.transpose();
      ++used;
    }
    const double w = o.smoothness * std::max(used, m) / m;
    for (int j = 1; j + 1 < m; ++j) {
      const int idx[3] = {j - 1, j, j + 1};
      const double v[3] = {1, -2, 1};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) A(idx[r], idx[c]) += w * v[r] * v[c];
    }
    // Inextensibility, linearized about the current chain: each segment towards the rope's
    // length per segment along its current direction.
    const double h = in.length / (m - 1);
    const double wl = o.length_weight * std::max(used, m) / m;
    for (int j = 0; j + 1 < m; ++j) {
      const Vector3d tangent = (chain[j + 1] - chain[j]).normalized();
      A(j, j) += wl;
      A(j + 1, j + 1) += wl;
      A(j, j + 1) -= wl;
      A(j + 1, j) -= wl;
      b.row(j) -= wl * h * tangent.transpose();
      b.row(j + 1) += wl * h * tangent.transpose();
    }
    // A small pull towards the current chain keeps the system definite where nothing else does.
    const double ridge = 1e-6 * w;
    for (int j = 0; j < m; ++j) {
      A(j, j) += ridge;
      b.row(j) += ridge * chain[j].transpose();
    }
    // The ends are fixed: move their columns to the right-hand side and solve for the interior.
    const int k = m - 2;
    Eigen::MatrixXd rhs = b.middleRows(1, k);
    for (int e = 0; e < 2; ++e) {
      const int col = e == 0 ? 0 : m - 1;
      rhs -= A.block(1, col, k, 1) * in.grippers[e].transpose();
    }
    const Eigen::MatrixXd x = A.block(1, 1, k, k).llt().solve(rhs);
    Points next(m);
    next[0] = in.grippers[0];
    next[m - 1] = in.grippers[1];
    for (int j = 0; j < k; ++j) next[j + 1] = x.row(j).transpose();
    keepOutOfEnvironment(next, in);
    next = resampleByArcLength(next, m);
    double moved = 0;
    for (int j = 0; j < m; ++j) moved = std::max(moved, (next[j] - chain[j]).norm());
    chain = std::move(next);
    if (moved < o.stop_step) break;
  }
}

// Diagnoses the chain (see the header) and returns the robust residual mean(min(|d - r|, trim))
// over the cloud, the part of the score that picks the fresh or the prior fit.
double diagnose(const Points& chain, const Points& cloud, const RopeFitInput& in,
                const RopeFitOptions& o, RopeFitDiagnostics& d) {
  d.cloud_points = static_cast<int>(cloud.size());
  d.curve_length = polylineLength(chain);
  d.stretch = d.curve_length / in.length;
  double sum = 0, worst = 0, robust = 0;
  for (const Vector3d& q : cloud) {
    const double r = std::abs(project(chain, q).distance - in.radius);
    sum += r;
    worst = std::max(worst, r);
    robust += std::min(r, o.trim);
  }
  d.residual_mean = sum / static_cast<double>(cloud.size());
  d.residual_max = worst;
  // Curve samples every coverage_step (at least two), covered when a point is near.
  const int samples =
      std::max(2, static_cast<int>(std::ceil(d.curve_length / o.coverage_step)) + 1);
  const Points along = resampleByArcLength(chain, samples);
  const double near2 = std::pow(in.radius + o.coverage_distance, 2);
  const double step = d.curve_length / (samples - 1);
  int covered = 0;
  int open = -1;  // first sample of the current uncovered run
  for (int s = 0; s <= samples; ++s) {
    bool hit = true;
    if (s < samples) {
      hit = false;
      for (const Vector3d& q : cloud)
        if ((q - along[s]).squaredNorm() <= near2) {
          hit = true;
          break;
        }
      covered += hit;
    }
    if (!hit && open < 0) open = s;
    if (hit && open >= 0) {
      d.occluded.push_back(
          {std::max(0.0, (open - 0.5) * step), std::min(d.curve_length, (s - 0.5) * step)});
      open = -1;
    }
  }
  d.coverage = static_cast<double>(covered) / samples;
  return robust / static_cast<double>(cloud.size());
}

// A walk's points and each one's arc length along the chain it walked.
struct Walk {
  Points points;
  std::vector<double> arc;
};

// Walks the chain from its first node: each next point is where the chain (past the previous
// point's place on it) first comes `step` away from the previous point, in a straight line; the
// chain's end when it never does. Returns `count` points. Their arc lengths come from where the
// walk found them, not from a projection, which can land on another branch where the chain
// passes near itself.
Walk walk(const Points& chain, double step, int count) {
  std::vector<double> s(chain.size(), 0.0);
  for (size_t i = 1; i < chain.size(); ++i) s[i] = s[i - 1] + (chain[i] - chain[i - 1]).norm();
  Walk out{{chain.front()}, {0.0}};
  size_t seg = 0;  // the previous point lies on segment (seg, seg + 1), at parameter t
  double t = 0;
  while (static_cast<int>(out.points.size()) < count) {
    const Vector3d& p = out.points.back();
    bool found = false;
    for (; seg + 1 < chain.size() && !found; ++seg, t = 0) {
      const Vector3d a = (1 - t) * chain[seg] + t * chain[seg + 1], b = chain[seg + 1];
      if ((b - p).norm() < step) continue;
      // |a + u (b - a) - p| = step for u in [0, 1]; a is within step of p, b is not.
      const Vector3d ab = b - a, pa = a - p;
      const double qa = ab.squaredNorm(), qb = 2 * ab.dot(pa), qc = pa.squaredNorm() - step * step;
      const double u =
          qa > 0 ? (-qb + std::sqrt(std::max(0.0, qb * qb - 4 * qa * qc))) / (2 * qa) : 0.0;
      const double at = t + (1 - t) * std::clamp(u, 0.0, 1.0);
      out.points.push_back((1 - at) * chain[seg] + at * chain[seg + 1]);
      out.arc.push_back(s[seg] + at * (s[seg + 1] - s[seg]));
      t = at;
      found = true;
      break;
    }
    if (!found) {
      out.points.push_back(chain.back());
      out.arc.push_back(s.back());
    }
  }
  return out;
}

// Occluded arc length of the chain between its start and arc length `at`.
double occludedBefore(const std::vector<OccludedSpan>& spans, double at) {
  double sum = 0;
  for (const OccludedSpan& span : spans)
    sum += std::clamp(at - span.begin, 0.0, span.end - span.begin);
  return sum;
}

// The rope's points (see the header), and each one's arc length along the chain.
struct PlacedPoints {
  Points points;
  std::vector<double> arc;
  double walk_disagreement = 0;  // the largest distance along the chain between a point's walks
};

// Walked from the left gripper and from the right one at the rope's segment length, and blended
// by how much occluded chain each walk crossed to get there; a point's arc length is the same
// blend of the two walks' arc lengths (each walk's point lies on the chain).
PlacedPoints placePoints(const Points& chain, const std::vector<OccludedSpan>& occluded,
                         double length, int points, const RopeFitOptions& o) {
  const double step = length / (points - 1);
  const Walk left = walk(chain, step, points);
  Points reversed(chain.rbegin(), chain.rend());
  const Walk right = walk(reversed, step, points);
  const double total = polylineLength(chain), gaps = occludedBefore(occluded, total);
  PlacedPoints out{Points(points), std::vector<double>(points)};
  for (int i = 0; i < points; ++i) {
    const Vector3d& l = left.points[i];
    const Vector3d& r = right.points[points - 1 - i];
    const double w = static_cast<double>(i) / (points - 1);
    // The right walk's arc lengths run from the right gripper.
    const double at_l = left.arc[i], at_r = total - right.arc[points - 1 - i];
    const double crossed_l = occludedBefore(occluded, at_l);
    const double crossed_r = gaps - occludedBefore(occluded, at_r);
    double wl = (1 - w) * std::exp(-crossed_l / o.walk_gap_scale);
    double wr = w * std::exp(-crossed_r / o.walk_gap_scale);
    if (!(wl + wr > 0)) wl = wr = 1;
    out.points[i] = (wl * l + wr * r) / (wl + wr);
    out.arc[i] = (wl * at_l + wr * at_r) / (wl + wr);
    out.walk_disagreement = std::max(out.walk_disagreement, std::abs(at_l - at_r));
  }
  return out;
}

// Step 4 of the header: the points placed inside an occluded span come to rest under the rope
// simulation, every other point held where it was placed.
void settleOccluded(PlacedPoints& placed, const std::vector<OccludedSpan>& occluded,
                    const RopeFitInput& in) {
  if (in.environment == nullptr || occluded.empty() || in.points < 3) return;
  std::vector<int> seen;
  for (int i = 1; i + 1 < in.points; ++i) {
    const double at = placed.arc[i];
    const bool hidden = std::any_of(occluded.begin(), occluded.end(), [&](const OccludedSpan& o) {
      return at > o.begin && at < o.end;
    });
    if (!hidden) seen.push_back(i);
  }
  if (static_cast<int>(seen.size()) == in.points - 2) return;  // nothing hidden
  RopeSimSettings settings;
  settings.points = in.points;
  settings.length = in.length;
  settings.radius = in.radius;
  RopeSimulator sim(*in.environment, settings, {0, in.points - 1});
  for (const int i : seen) sim.pin(i);
  sim.reset(placed.points);
  sim.settle(settings.min_settle_time, settings.max_settle_time);
  sim.projectLengths();
  placed.points = sim.points();
}

// A refined chain with its diagnostics, its placed points and its score (see the header): the
// fresh and the prior fit are compared by the points they would give, not by their chains alone.
struct Candidate {
  RopeFitDiagnostics diagnostics;
  PlacedPoints placed;
  double score = 0;
};

Candidate placedCandidate(const Points& chain, const Points& cloud, const RopeFitInput& in,
                          const RopeFitOptions& o) {
  Candidate c;
  const double robust_residual = diagnose(chain, cloud, in, o, c.diagnostics);
  c.placed = placePoints(chain, c.diagnostics.occluded, in.length, in.points, o);
  c.diagnostics.walk_disagreement = c.placed.walk_disagreement;
  c.score = robust_residual + o.walk_disagreement_weight * c.placed.walk_disagreement;
  return c;
}

}  // namespace

RopeFit fitRope(const RopeFitInput& in, const RopeFitOptions& o) {
  AUGSCOPE_CHECK(in.cloud != nullptr && in.points >= 2 && o.nodes_per_segment >= 1,
                 "cloud %p, %d points, %d nodes per segment", static_cast<const void*>(in.cloud),
                 in.points, o.nodes_per_segment);
  RopeFit fit;
  const Points& cloud = *in.cloud;
  if (cloud.empty()) {
    fit.error = "no rope points to fit";
    return fit;
  }
  double nearest = INFINITY;
  for (const Vector3d& g : in.grippers)
    for (const Vector3d& q : cloud) nearest = std::min(nearest, (q - g).norm());
  if (nearest > o.max_gripper_distance) {
    fit.error = "the rope's points are " + format("%.3f m", nearest) +
                " from the nearer gripper, expected at most " +
                format("%.3f m", o.max_gripper_distance);
    return fit;
  }
  const int m = o.nodes_per_segment * (in.points - 1) + 1;

  // The prior moved with the grippers starts a second refinement.
  Points moved_prior;
  if (in.prior != nullptr && static_cast<int>(in.prior->size()) == in.points) {
    const Points& prior = *in.prior;
    const Vector3d d0 = in.grippers[0] - prior.front(), d1 = in.grippers[1] - prior.back();
    Points moved(prior.size());
    for (int i = 0; i < in.points; ++i) {
      const double w = static_cast<double>(i) / (in.points - 1);
      moved[i] = prior[i] + (1 - w) * d0 + w * d1;
    }
    moved_prior = resampleByArcLength(moved, m);
  }
  const Points nodes = skeleton(cloud, o);
  // The ordering's cost grows with the cube of the node count: a cloud spread over much more
  // than a rope's length is no rope.
  const int max_nodes = static_cast<int>(2 * in.length / o.node_spacing) + 20;
  if (static_cast<int>(nodes.size()) > max_nodes) {
    fit.error = "the rope's points spread over " + std::to_string(nodes.size()) +
                " skeleton nodes, more than a rope of " + format("%.3f m", in.length) + " gives (" +
                std::to_string(max_nodes) + ")";
    return fit;
  }
  Points fresh = resampleByArcLength(orderedPath(nodes, in.grippers), m);
  refine(fresh, cloud, in, o);
  Candidate chosen = placedCandidate(fresh, cloud, in, o);
  if (!moved_prior.empty()) {
    Points from_prior = moved_prior;
    refine(from_prior, cloud, in, o);
    Candidate prior = placedCandidate(from_prior, cloud, in, o);
    if (prior.score <= chosen.score) {
      chosen = std::move(prior);
      chosen.diagnostics.from_prior = true;
    }
  }
  if (o.settle_occluded) settleOccluded(chosen.placed, chosen.diagnostics.occluded, in);
  fit.diagnostics = std::move(chosen.diagnostics);
  fit.rope = std::move(chosen.placed.points);
  return fit;
}

}  // namespace augment
