// Evaluation (augment/evaluation.h): the re-simulation floor of the bundled recordings, transforms
// that must score far above it (rope turned sideways, rope pushed into the engine), relevance and
// coverage on constructed cases, and seeded, reproducible bootstrap intervals.
#include "augment/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "augment/example.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "common/run_command.h"

namespace {

using namespace augment;

struct Bay {
  Scene scene;
  SignedDistanceField sdf;
};

const Bay& bay() {
  static const Bay* b = [] {
    auto* out = new Bay;
    out->scene = loadScene(testing_common::sourceDir() / "scenes/engine_bay.json");
    out->sdf = sceneSdf(out->scene, defaultSdfCacheDir());
    return out;
  }();
  return *b;
}

Example bundled(const std::string& name) {
  return loadExample(testing_common::examplePath(name));
}

ResimulationError resim(const Example& e) {
  return resimulationError(bay().sdf, ropeSimSettings(bay().scene), heldIndices(bay().scene), e);
}

// The whole example moved rigidly by X about its rope centroid (state 0), as an augmentation
// moves it.
Example moved(const Example& e, const RigidTransform& X) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : e.states[0].rope) c += p;
  c /= e.states[0].rope.size();
  Example out = e;
  for (State& s : out.states) {
    for (auto& p : s.rope) p = X.apply(p, c);
    for (auto& g : s.grippers) g = X.apply(g, c);
  }
  for (Action& a : out.actions)
    for (auto& g : a.grippers) g = X.apply(g, c);
  return out;
}

TEST(Evaluation, BundledRecordingsResimulateAtTheFloor) {
  for (const char* name : {"hanging_free", "draped_engine", "on_platform_push", "snagged_pulley"}) {
    const ResimulationError e = resim(bundled(name));
    EXPECT_LT(e.mean, 1e-6) << name;  // the recordings were made by this simulator
    EXPECT_LT(e.max, 1e-6) << name;
  }
}

TEST(Evaluation, RopeTurnedSidewaysScoresFarAboveTheFloor) {
  const Example e = bundled("hanging_free");
  RigidTransform X;
  X.R = expSo3(Eigen::Vector3d(M_PI / 2, 0, 0));  // the hanging rope now sticks out sideways
  const ResimulationError r = resim(moved(e, X));
  EXPECT_GT(r.mean, 0.05);  // gravity pulls it back down: centimetres, not micrometres
  EXPECT_GT(r.max, 0.1);
}

TEST(Evaluation, RopePushedIntoTheEngineScoresFarAboveTheFloor) {
  const Example e = bundled("draped_engine");
  RigidTransform X;
  X.t = Eigen::Vector3d(0, 0, -0.12);  // 12 cm down: through the engine block it lies on
  const Example pushed = moved(e, X);
  const ResimulationError r = resim(pushed);
  EXPECT_GT(r.mean, 0.02);
  const Relevance rel = relevance(bay().sdf, relevanceRule(bay().scene), e, pushed);
  EXPECT_GT(rel.delta_min_distance, 0.05);  // from resting on it to deep inside it
}

TEST(Evaluation, SmallRotationAboutVerticalStaysNearTheFloor) {
  // Free-hanging rope turned 0.2 rad about z: gravity acts the same; the simulator agrees.
  const Example e = bundled("hanging_free");
  RigidTransform X;
  X.R = expSo3(Eigen::Vector3d(0, 0, 0.2));
  EXPECT_LT(resim(moved(e, X)).mean, 0.01);
}

TEST(Evaluation, IdentityKeepsEveryContact) {
  const Example e = bundled("draped_engine");
  const Relevance r = relevance(bay().sdf, relevanceRule(bay().scene), e, e);
  EXPECT_GT(r.original_contacts, 0);
  EXPECT_DOUBLE_EQ(r.contact_kept, 1.0);
  EXPECT_DOUBLE_EQ(r.delta_min_distance, 0.0);
}

TEST(Evaluation, LiftingOffTheEngineLosesContacts) {
  const Example e = bundled("draped_engine");
  RigidTransform X;
  X.t = Eigen::Vector3d(0, 0, 0.3);
  const Relevance r = relevance(bay().sdf, relevanceRule(bay().scene), e, moved(e, X));
  EXPECT_LT(r.contact_kept, 0.1);
}

TEST(Evaluation, WorkspaceShareCountsPointsOutside) {
  RelevanceRule rule;
  rule.workspace.min = Eigen::Vector3d(-1, -1, -1);
  rule.workspace.max = Eigen::Vector3d(1, 1, 1);
  Example a;
  a.states.resize(1);
  a.states[0].rope = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0)};
  Example b = a;
  b.states[0].rope[1] = Eigen::Vector3d(5, 0, 0);
  EXPECT_DOUBLE_EQ(relevance(bay().sdf, rule, a, b).in_workspace, 0.5);
}

TEST(Evaluation, TransformCoverageCountsBinsPerAxis) {
  TransformBounds b;  // ±0.25 m, ±0.5 rad
  Vector6d lo = Vector6d::Zero(), hi = Vector6d::Zero();
  lo << -0.25, -0.25, -0.25, -0.5, -0.5, -0.5;
  hi << 0.249, 0.249, 0.249, 0.499, 0.499, 0.499;
  const Vector6d zero = Vector6d::Zero();
  EXPECT_DOUBLE_EQ(transformCoverage({&zero}, b), 1.0 / kTransformBins);
  EXPECT_DOUBLE_EQ(transformCoverage({&lo, &hi}, b), 2.0 / kTransformBins);
  const Vector6d outside = Vector6d::Constant(3.0);
  EXPECT_DOUBLE_EQ(transformCoverage({&outside}, b), 0.0);
  std::vector<Vector6d> all(kTransformBins);
  std::vector<const Vector6d*> ptrs;
  for (int i = 0; i < kTransformBins; ++i) {
    const double u = (i + 0.5) / kTransformBins;
    all[i] << -0.25 + 0.5 * u, -0.25 + 0.5 * u, -0.25 + 0.5 * u, -0.5 + u, -0.5 + u, -0.5 + u;
    ptrs.push_back(&all[i]);
  }
  EXPECT_DOUBLE_EQ(transformCoverage(ptrs, b), 1.0);
}

TEST(Evaluation, MapCoverageCountsCellsFromAbove) {
  Aabb ws;
  ws.min = Eigen::Vector3d(0, 0, 0);
  ws.max = Eigen::Vector3d(0.5, 0.5, 1);  // 10 x 10 cells
  const std::vector<Points> one = {
      {Eigen::Vector3d(0.01, 0.01, 0.5), Eigen::Vector3d(0.02, 0.02, 0.9)}};
  EXPECT_DOUBLE_EQ(mapCoverage({&one}, ws), 0.01);  // two points, one cell, height ignored
  const std::vector<Points> two = {{Eigen::Vector3d(0.49, 0.49, 0.5), Eigen::Vector3d(2, 2, 0.5)}};
  EXPECT_DOUBLE_EQ(mapCoverage({&one, &two}, ws), 0.02);  // the outside point covers nothing
}

std::vector<ScoredExample> syntheticSet(int n) {
  std::vector<ScoredExample> v(n);
  for (int i = 0; i < n; ++i) {
    v[i].method = "optimize";
    v[i].accepted = v[i].used = i % 3 != 0;
    v[i].resim.mean = 0.001 * i;
    v[i].resim.max = 0.002 * i;
    v[i].relevance.contact_kept = i % 2 ? 1.0 : 0.5;
    v[i].tangent << 0.01 * i, 0, 0, 0, 0, 0.02 * i;
    v[i].ropes = {{Eigen::Vector3d(0.01 * i, 0.5, 0.3)}};
  }
  return v;
}

TEST(Evaluation, SummaryIsReproducibleAndItsIntervalsBracketTheMean) {
  const std::vector<ScoredExample> set = syntheticSet(60);
  std::vector<const ScoredExample*> ptrs;
  for (const auto& e : set) ptrs.push_back(&e);
  SummaryOptions o;
  o.workspace.min = Eigen::Vector3d(-0.5, 0, 0);
  o.workspace.max = Eigen::Vector3d(0.5, 1, 1);
  o.bootstrap = 400;
  o.seed = 7;
  const MethodSummary a = summarize(ptrs, o), b = summarize(ptrs, o);
  EXPECT_EQ(a.total, 60);
  EXPECT_EQ(a.accepted, 40);
  EXPECT_NEAR(a.metrics[kAcceptedShare].value, 40.0 / 60, 1e-12);
  for (int id = 0; id < kMetricCount; ++id) {
    EXPECT_EQ(a.metrics[id].lo, b.metrics[id].lo) << kMetrics[id].key;
    EXPECT_EQ(a.metrics[id].hi, b.metrics[id].hi) << kMetrics[id].key;
  }
  for (int id : {kAcceptedShare, kResimMean, kResimMax, kContactKept}) {
    EXPECT_LE(a.metrics[id].lo, a.metrics[id].value) << kMetrics[id].key;
    EXPECT_GE(a.metrics[id].hi, a.metrics[id].value) << kMetrics[id].key;
    EXPECT_LT(a.metrics[id].lo, a.metrics[id].hi) << kMetrics[id].key;
  }
  // Mean resim of the used ones (i not divisible by 3) is the plain mean.
  double sum = 0;
  int n = 0;
  for (int i = 0; i < 60; ++i)
    if (i % 3) sum += 0.001 * i, ++n;
  EXPECT_NEAR(a.metrics[kResimMean].value, sum / n, 1e-12);
  o.seed = 8;
  const MethodSummary c = summarize(ptrs, o);
  EXPECT_NE(a.metrics[kResimMean].lo, c.metrics[kResimMean].lo);  // the seed decides the draws
}

}  // namespace
