#include "augment/evaluation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "augment/seeds.h"

namespace augment {

const std::array<MetricInfo, kMetricCount> kMetrics = {{
    {"accepted_share", "accepted", "share"},
    {"resim_mean", "resim mean", "m"},
    {"resim_max", "resim max", "m"},
    {"impossible_share", "resim > 5 cm", "share"},
    {"contact_kept", "contacts kept", "share"},
    {"delta_min_distance", "|Δd−|", "m"},
    {"in_workspace", "in workspace", "share"},
    {"spread_tx", "σ tx", "m"},
    {"spread_ty", "σ ty", "m"},
    {"spread_tz", "σ tz", "m"},
    {"spread_rx", "σ rx", "rad"},
    {"spread_ry", "σ ry", "rad"},
    {"spread_rz", "σ rz", "rad"},
    {"transform_coverage", "[T−,T+] covered", "share"},
    {"map_coverage", "map covered", "share"},
}};

ResimulationError resimulationError(const SignedDistanceField& sdf, const RopeSimSettings& settings,
                                    const std::array<int, 2>& held, const Example& example) {
  if (example.states.size() < 2 || example.actions.size() + 1 != example.states.size())
    throw std::invalid_argument("resimulationError: need states.size() - 1 actions");
  ResimulationError e;
  Points rope = example.states[0].rope;
  std::array<Eigen::Vector3d, 2> grippers = example.states[0].grippers;
  double sum = 0;
  int count = 0;
  for (size_t k = 0; k + 1 < example.states.size(); ++k) {
    RopeSimSummary summary;
    rope = simulateAction(sdf, settings, rope, grippers, example.actions[k], held, &summary);
    grippers = example.actions[k].grippers;
    e.settled = e.settled && summary.settled;
    const Points& recorded = example.states[k + 1].rope;
    for (size_t i = 0; i < rope.size(); ++i) {
      const double d = (rope[i] - recorded[i]).norm();
      sum += d;
      e.max = std::max(e.max, d);
      ++count;
    }
  }
  e.mean = count > 0 ? sum / count : 0;
  return e;
}

RelevanceRule relevanceRule(const Scene& scene) {
  RelevanceRule rule;
  rule.contact_distance = scene.rope.radius + scene.occupancy.contact_margin;
  rule.workspace = scene.workspace;
  return rule;
}

namespace {

bool inside(const Aabb& box, const Eigen::Vector3d& p) {
  return (p.array() >= box.min.array()).all() && (p.array() <= box.max.array()).all();
}

}  // namespace

Relevance relevance(const SignedDistanceField& sdf, const RelevanceRule& rule,
                    const Example& original, const Example& augmented) {
  if (original.states.size() != augmented.states.size())
    throw std::invalid_argument("relevance: state counts differ");
  Relevance r;
  int kept = 0, points = 0, inside_count = 0;
  double dmin_sum = 0;
  for (size_t k = 0; k < original.states.size(); ++k) {
    const Points& p = original.states[k].rope;
    const Points& q = augmented.states[k].rope;
    if (p.size() != q.size()) throw std::invalid_argument("relevance: point counts differ");
    double min_p = std::numeric_limits<double>::infinity();
    double min_q = min_p;
    for (size_t i = 0; i < p.size(); ++i) {
      const double dp = sdf.value(p[i]);
      const double dq = sdf.value(q[i]);
      min_p = std::min(min_p, dp);
      min_q = std::min(min_q, dq);
      if (dp < rule.contact_distance) {
        ++r.original_contacts;
        if (dq < rule.contact_distance) ++kept;
      }
      if (inside(rule.workspace, q[i])) ++inside_count;
      ++points;
    }
    dmin_sum += std::abs(min_q - min_p);
  }
  if (r.original_contacts > 0) r.contact_kept = double(kept) / r.original_contacts;
  r.delta_min_distance = original.states.empty() ? 0 : dmin_sum / original.states.size();
  r.in_workspace = points > 0 ? double(inside_count) / points : 1;
  return r;
}

double transformCoverage(const std::vector<const Vector6d*>& tangents, const TransformBounds& b) {
  Vector6d lo, hi;
  lo << b.translation_min, b.rotation_min;
  hi << b.translation_max, b.rotation_max;
  double share = 0;
  for (int axis = 0; axis < 6; ++axis) {
    std::array<bool, kTransformBins> hit{};
    const double width = hi[axis] - lo[axis];
    for (const Vector6d* xi : tangents) {
      const double u = width > 0 ? ((*xi)[axis] - lo[axis]) / width : 0;
      if (u < 0 || u > 1) continue;  // outside the bounds covers nothing of them
      hit[std::min(kTransformBins - 1, static_cast<int>(u * kTransformBins))] = true;
    }
    share += double(std::count(hit.begin(), hit.end(), true)) / kTransformBins;
  }
  return share / 6;
}

double mapCoverage(const std::vector<const std::vector<Points>*>& ropes, const Aabb& workspace) {
  const int nx = std::max(
      1, static_cast<int>(std::ceil((workspace.max.x() - workspace.min.x()) / kMapCell - 1e-9)));
  const int ny = std::max(
      1, static_cast<int>(std::ceil((workspace.max.y() - workspace.min.y()) / kMapCell - 1e-9)));
  std::vector<bool> hit(static_cast<size_t>(nx) * ny, false);
  for (const std::vector<Points>* states : ropes) {
    for (const Points& rope : *states) {
      for (const Eigen::Vector3d& p : rope) {
        if (!inside(workspace, p)) continue;
        const int ix = std::min(nx - 1, static_cast<int>((p.x() - workspace.min.x()) / kMapCell));
        const int iy = std::min(ny - 1, static_cast<int>((p.y() - workspace.min.y()) / kMapCell));
        hit[static_cast<size_t>(iy) * nx + ix] = true;
      }
    }
  }
  return double(std::count(hit.begin(), hit.end(), true)) / hit.size();
}

namespace {

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

// Population standard deviation (the spread of the set itself, not an estimate).
double stddev(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / v.size());
}

// Every metric of one set (the whole set, or one bootstrap resample of it); `count` receives the
// examples each metric is over.
std::array<double, kMetricCount> metricsOf(const std::vector<const ScoredExample*>& all,
                                           const SummaryOptions& o,
                                           std::array<int, kMetricCount>* count) {
  std::vector<const ScoredExample*> acc;
  int accepted = 0;
  for (const ScoredExample* e : all) {
    if (e->used) acc.push_back(e);
    accepted += e->accepted ? 1 : 0;
  }
  std::array<std::vector<double>, kMetricCount> columns;
  std::vector<const Vector6d*> tangents;
  std::vector<const std::vector<Points>*> ropes;
  for (const ScoredExample* e : acc) {
    columns[kResimMean].push_back(e->resim.mean);
    columns[kResimMax].push_back(e->resim.max);
    columns[kImpossibleShare].push_back(e->resim.mean > kImpossibleError ? 1 : 0);
    if (!std::isnan(e->relevance.contact_kept))
      columns[kContactKept].push_back(e->relevance.contact_kept);
    columns[kDeltaMinDistance].push_back(e->relevance.delta_min_distance);
    columns[kInWorkspace].push_back(e->relevance.in_workspace);
    for (int a = 0; a < 6; ++a) columns[kSpreadTx + a].push_back(e->tangent[a]);
    tangents.push_back(&e->tangent);
    ropes.push_back(&e->ropes);
  }
  std::array<double, kMetricCount> m;
  m.fill(std::numeric_limits<double>::quiet_NaN());
  if (!all.empty()) m[kAcceptedShare] = double(accepted) / all.size();
  for (int id :
       {kResimMean, kResimMax, kImpossibleShare, kContactKept, kDeltaMinDistance, kInWorkspace})
    m[id] = mean(columns[id]);
  for (int a = 0; a < 6; ++a) m[kSpreadTx + a] = stddev(columns[kSpreadTx + a]);
  if (!acc.empty()) {
    m[kTransformCoverage] = transformCoverage(tangents, o.bounds);
    m[kMapCoverage] = mapCoverage(ropes, o.workspace);
  }
  if (count != nullptr) {
    count->fill(static_cast<int>(acc.size()));
    (*count)[kAcceptedShare] = static_cast<int>(all.size());
    (*count)[kContactKept] = static_cast<int>(columns[kContactKept].size());
  }
  return m;
}

// Linear interpolation between order statistics of the finite values.
double percentile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

MethodSummary summarize(const std::vector<const ScoredExample*>& examples,
                        const SummaryOptions& options) {
  MethodSummary s;
  if (!examples.empty()) s.method = examples.front()->method;
  s.total = static_cast<int>(examples.size());
  for (const ScoredExample* e : examples) {
    s.accepted += e->accepted ? 1 : 0;
    s.used += e->used ? 1 : 0;
  }
  std::array<int, kMetricCount> counts{};
  const std::array<double, kMetricCount> whole = metricsOf(examples, options, &counts);
  std::array<std::vector<double>, kMetricCount> draws;
  Rng rng(options.seed);
  std::vector<const ScoredExample*> resample(examples.size());
  for (int b = 0; b < options.bootstrap && !examples.empty(); ++b) {
    for (auto& e : resample) {
      const size_t i =
          std::min(examples.size() - 1, static_cast<size_t>(rng.uniform01() * examples.size()));
      e = examples[i];
    }
    const std::array<double, kMetricCount> m = metricsOf(resample, options, nullptr);
    for (int id = 0; id < kMetricCount; ++id) draws[id].push_back(m[id]);
  }
  for (int id = 0; id < kMetricCount; ++id) {
    Interval& in = s.metrics[id];
    in.value = whole[id];
    in.n = counts[id];
    in.lo = options.bootstrap > 0 ? percentile(draws[id], 0.025) : whole[id];
    in.hi = options.bootstrap > 0 ? percentile(draws[id], 0.975) : whole[id];
  }
  return s;
}

}  // namespace augment
