// objectives: every objective of the one list (objective_list.h) against central differences, plus
// the values of each objective in situations whose answer is known by hand, on the synthetic
// box-on-a-floor task with an analytic SDF (tests/common/synthetic_scene.h).
#include "augment/objectives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "augment/seeds.h"
#include "common/gradient_checker.h"
#include "common/synthetic_scene.h"

namespace augment {
namespace {

using testing_common::syntheticDistance;

class ObjectivesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sdf_ = testing_common::syntheticSdf();
    scene_ = testing_common::syntheticScene();
    example_ = testing_common::syntheticExample();
    moved_ = collectMovedPoints(example_, scene_.occupancy.points_per_segment);
    objectives_ = makeObjectives(scene_, sdf_, moved_);
    theta_ = scene_.rope.radius + scene_.occupancy.contact_margin;
  }

  static RigidTransform tangent(double tx, double ty, double tz, double wx, double wy, double wz) {
    Vector6d xi;
    xi << tx, ty, tz, wx, wy, wz;
    return RigidTransform::fromTangent(xi);
  }

  SignedDistanceField sdf_;
  Scene scene_;
  Example example_;
  MovedPoints moved_;
  ObjectiveSet objectives_;
  double theta_ = 0;
};

TEST_F(ObjectivesTest, MovedPointsLayoutAndCentroid) {
  const MovedPointLayout& L = moved_.layout;
  EXPECT_EQ(L.densePerState(), 24 * 5 + 1);
  EXPECT_EQ(L.size(), 2 * 121 + 4);
  EXPECT_EQ(moved_.points[L.ropeIndex(1, 7)], example_.states[1].rope[7]);
  EXPECT_EQ(moved_.points[L.gripperIndex(1, 1)], example_.states[1].grippers[1]);
  const MovedPointRef r = L.ref(L.ropeIndex(1, 3) + 2);
  EXPECT_EQ(r.kind, MovedPointRef::Kind::kRope);
  EXPECT_EQ(r.state, 1);
  EXPECT_EQ(r.index, 3);
  EXPECT_DOUBLE_EQ(r.fraction, 0.4);
  EXPECT_EQ(L.ref(L.gripperIndex(0, 1)).kind, MovedPointRef::Kind::kGripper);
  // The rope is symmetric in x; states differ by (0, 0.05, 0.15).
  EXPECT_NEAR(moved_.centroid.x(), 0.0, 1e-15);
  EXPECT_NEAR(moved_.centroid.y(), 0.825, 1e-14);
  EXPECT_NEAR(moved_.centroid.z(), 0.31 + 0.075, 1e-14);
}

TEST_F(ObjectivesTest, TargetCostAndGradientAreHalfSquaredDistance) {
  const TargetObjective target(tangent(0.1, 0, 0, 0, 0, 0.2));
  double cost = 0;
  Vector6d g;
  target.evaluate(TransformedPoints(moved_, RigidTransform()), &cost, &g, nullptr);
  EXPECT_NEAR(cost, 0.5 * (0.01 + 0.04), 1e-15);
  Vector6d expected;
  expected << -0.1, 0, 0, 0, 0, -0.2;
  EXPECT_LT((g - expected).norm(), 1e-15);
}

TEST_F(ObjectivesTest, BboxSumsTheViolationsOfTheRecordedPoints) {
  // Shifted +0.5 m in x the rope spans x ∈ [0.1, 0.9]; points 19…24 of each state pass s+ = 0.7,
  // by i/30 − 0.6 each: Σ = 129/30 − 3.6 = 0.7 per state.
  double cost = 0;
  Vector6d g;
  std::vector<PointContribution> contributions;
  objectives_.bbox.evaluate(TransformedPoints(moved_, tangent(0.5, 0, 0, 0, 0, 0)), &cost, &g,
                            &contributions);
  EXPECT_NEAR(cost, 1.4, 1e-12);
  EXPECT_NEAR(g[0], 12.0, 1e-12);
  EXPECT_NEAR(g.segment<2>(1).norm(), 0.0, 1e-12);
  ASSERT_EQ(contributions.size(), 12u);
  for (const PointContribution& c : contributions) {
    EXPECT_EQ(c.kind, ContributionKind::kBbox);
    EXPECT_EQ(c.vector, Eigen::Vector3d(-1, 0, 0));
  }
  objectives_.bbox.evaluate(TransformedPoints(moved_, RigidTransform()), &cost, &g, nullptr);
  EXPECT_EQ(cost, 0.0);
}

TEST_F(ObjectivesTest, ValidPenalizesTiltBeyondTheThresholdOnly) {
  double cost = 0;
  Vector6d g;
  objectives_.valid.evaluate(TransformedPoints(moved_, tangent(0, 0, 0, 0, 0, 2.5)), &cost, &g,
                             nullptr);
  EXPECT_EQ(cost, 0.0) << "yaw is free";
  objectives_.valid.evaluate(TransformedPoints(moved_, tangent(0, 0, 0, 0.5, 0, 0)), &cost, &g,
                             nullptr);
  EXPECT_NEAR(cost, (0.5 - 0.35) * (0.5 - 0.35), 1e-15);
  // Tilted about +x, the descent −g rotates back about −x: g_ω = 2 (0.15) (1, 0, 0).
  Vector6d expected;
  expected << 0, 0, 0, 0.3, 0, 0;
  EXPECT_LT((g - expected).norm(), 1e-14);
}

TEST_F(ObjectivesTest, IdentityKeepsOccupancy) {
  double cost = 1;
  std::vector<PointContribution> contributions;
  const TransformedPoints q(moved_, RigidTransform());
  objectives_.occupancy.evaluate(q, &cost, nullptr, &contributions);
  EXPECT_EQ(cost, 0.0);
  EXPECT_TRUE(contributions.empty());
  EXPECT_EQ(objectives_.occupancy.count(q).flips(), 0);
}

TEST_F(ObjectivesTest, LiftingOffTheBoxAttractsExactlyThePointsThatRestedOnIt) {
  const double lift = 0.02;
  const TransformedPoints q(moved_, tangent(0, 0, lift, 0, 0, 0));
  double cost = 0;
  Vector6d g;
  std::vector<PointContribution> contributions;
  objectives_.occupancy.evaluate(q, &cost, &g, &contributions);
  std::set<int> resting;
  double expected_cost = 0;
  for (const int i : moved_.dense) {
    if (syntheticDistance(moved_.points[i]) < theta_) {
      resting.insert(i);
      expected_cost += syntheticDistance(q.points[i]) - theta_;
    }
  }
  ASSERT_GE(resting.size(), 45u) << "x ∈ [−0.15, 0.15] of state 0 lies on the box";
  std::set<int> attracted;
  for (const PointContribution& c : contributions) {
    EXPECT_EQ(c.kind, ContributionKind::kAttract) << c.point;
    EXPECT_LT(c.vector.z(), -0.5) << "pulled back down to the box";
    attracted.insert(c.point);
  }
  EXPECT_EQ(attracted, resting);
  // Trilinear interpolation of the box distance is exact above the face, off by < 5e-4 per point
  // near its edges, where the distance is curved.
  EXPECT_NEAR(cost, expected_cost, 2e-3);
  EXPECT_GT(g[2], 0.9 * static_cast<double>(resting.size()));
  EXPECT_EQ(objectives_.occupancy.count(q).lost, static_cast<int>(resting.size()));
}

TEST_F(ObjectivesTest, SinkingIntoTheBoxIsAPenetrationPushedOut) {
  const TransformedPoints q(moved_, tangent(0, 0, -0.02, 0, 0, 0));
  double cost = 0;
  std::vector<PointContribution> contributions;
  objectives_.occupancy.evaluate(q, &cost, nullptr, &contributions);
  ASSERT_FALSE(contributions.empty());
  int straight_up = 0;
  for (const PointContribution& c : contributions) {
    EXPECT_EQ(c.kind, ContributionKind::kPenetration) << "still occupied: no attract/repel";
    EXPECT_GT(c.vector.z(), 0.3) << "pushed up (near the box edges also sideways)";
    straight_up += c.vector.z() > 0.99;
  }
  EXPECT_GE(straight_up, static_cast<int>(0.8 * contributions.size()));
  // Points well inside the top face are 1 cm deep: cost −tol − SDF = 7 mm each.
  const int n = static_cast<int>(contributions.size());
  EXPECT_GE(n, 39);  // |x| < 0.13: 39 densified points of state 0
  EXPECT_NEAR(cost, 0.007 * n, 0.002 * n);
  EXPECT_EQ(objectives_.occupancy.count(q).penetrations, n);
  EXPECT_EQ(objectives_.occupancy.count(q).flips(), 0);
}

TEST_F(ObjectivesTest, NewContactRepels) {
  // Down 0.15 m: state 1 takes state 0's place on the box (new contact), state 0 sinks deep.
  const TransformedPoints q(moved_, tangent(0, -0.05, -0.15, 0, 0, 0));
  std::vector<PointContribution> contributions;
  objectives_.occupancy.evaluate(q, nullptr, nullptr, &contributions);
  int repelled = 0;
  for (const PointContribution& c : contributions) {
    if (c.kind != ContributionKind::kRepel) continue;
    ++repelled;
    EXPECT_GE(c.point, moved_.layout.densePerState()) << "only state 1 gains contact";
    EXPECT_GT(c.vector.z(), 0.3) << "pushed up (near the box edges also sideways)";
  }
  EXPECT_GE(repelled, 45);
  EXPECT_EQ(objectives_.occupancy.count(q).gained, repelled);
}

TEST_F(ObjectivesTest, DeltaMinDistanceFollowsTheOriginallyClosestPoint) {
  const DeltaMinDistanceObjective& dmin = objectives_.delta_min_distance;
  EXPECT_NEAR(dmin.original_sdf, 0.01, 1e-6);  // resting on the box top (float grid values)
  EXPECT_LT(dmin.point, moved_.layout.densePerState());
  double cost = 0;
  Vector6d g;
  std::vector<PointContribution> contributions;
  dmin.evaluate(TransformedPoints(moved_, tangent(0, 0, 0.02, 0, 0, 0)), &cost, &g, &contributions);
  EXPECT_NEAR(cost, 0.02, 1e-6);
  EXPECT_NEAR(g[2], 1.0, 1e-4);
  ASSERT_EQ(contributions.size(), 1u);
  EXPECT_EQ(contributions[0].kind, ContributionKind::kDeltaMinDistance);
  EXPECT_NEAR(contributions[0].vector.z(), -1.0, 1e-4);
}

TEST_F(ObjectivesTest, LipschitzBoundHoldsEverywhereIncludingOutsideTheGrid) {
  const double L = objectives_.occupancy.lipschitz;
  // The per-block computation (sdf.h lipschitzBounds) gives the same global bound.
  EXPECT_EQ(L, interpolantLipschitzBound(sdf_));
  // An exact distance field has neighbour differences ≤ h: L ≤ √(1 + 1 + 1 + 1) = 2, up to the
  // float rounding of the stored values (~1e-7 m per value over h = 1 cm: 1e-5 relative).
  EXPECT_LE(L, 2.0 + 1e-4);
  EXPECT_GE(L, std::sqrt(2.0));
  Rng rng(17);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d a(rng.uniform(-1, 1), rng.uniform(-0.2, 1.8), rng.uniform(-0.3, 1.1));
    const Eigen::Vector3d b = a + 0.05 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    worst = std::max(worst, std::abs(sdf_.value(a) - sdf_.value(b)) / (a - b).norm());
  }
  EXPECT_LE(worst, L);
}

// TransformedPoints::set writes R p + offset out by hand for speed; it must give Eigen's bits.
TEST_F(ObjectivesTest, TransformedPointsGiveEigensBits) {
  Rng rng(23);
  for (int n = 0; n < 50; ++n) {
    Vector6d xi;
    for (int a = 0; a < 6; ++a) xi[a] = a < 3 ? 0.3 * rng.normal() : rng.normal();
    const RigidTransform X = RigidTransform::fromTangent(xi);
    const TransformedPoints q(moved_, X);
    const Eigen::Vector3d offset = moved_.centroid + X.t - X.R * moved_.centroid;
    for (size_t i = 0; i < moved_.points.size(); ++i) {
      const Eigen::Vector3d expected = X.R * moved_.points[i] + offset;
      ASSERT_EQ(q.points[i], expected) << "point " << i;
    }
  }
}

TEST_F(ObjectivesTest, QueryMemoNeverChangesTheResult) {
  // A random walk like the solver's: the reused points (with memo) against fresh ones.
  TransformedPoints reused;
  RigidTransform X;
  Rng rng(5);
  int skipped_any = 0;
  for (int step = 0; step < 200; ++step) {
    Vector6d d;
    for (int a = 0; a < 6; ++a) d[a] = (a < 3 ? 0.01 : 0.03) * rng.normal();
    X = perturbLeft(X, d);
    reused.set(moved_, X);
    const TransformedPoints fresh(moved_, X);
    double c1 = 0, c2 = 0;
    Vector6d g1, g2;
    std::vector<PointContribution> k1, k2;
    objectives_.occupancy.evaluate(reused, &c1, &g1, &k1);
    objectives_.occupancy.evaluate(fresh, &c2, &g2, &k2);
    ASSERT_EQ(c1, c2) << step;
    ASSERT_EQ(g1, g2) << step;
    ASSERT_EQ(k1.size(), k2.size()) << step;
    for (size_t i = 0; i < k1.size(); ++i) {
      ASSERT_EQ(k1[i].point, k2[i].point);
      ASSERT_EQ(k1[i].kind, k2[i].kind);
      ASSERT_EQ(k1[i].vector, k2[i].vector);
    }
    for (const double r2 : reused.memo.radius2) skipped_any += r2 > 0.025 * 0.025;
  }
  EXPECT_GT(skipped_any, 0) << "the memo had points far from any decision";
}

// ---- The gradient test over the one list: a new objective in ObjectiveSet::forEach gets it. ----

class ObjectiveGradientTest : public ObjectivesTest, public ::testing::WithParamInterface<int> {};

TEST_P(ObjectiveGradientTest, MatchesCentralDifferences) {
  objectives_.target = TargetObjective(tangent(0.2, -0.1, 0.05, 0.3, 0.2, -0.4));
  // Transforms that make each objective active: small lift-off, large tilt and sinking, near-π yaw
  // out of the workspace, deep in the box, tilt near the floor.
  // Translations are off the 1 cm grid so that no point sits on a cell face (the synthetic rope's
  // recorded points lie on grid planes, where the interpolant's gradient jumps).
  const std::vector<RigidTransform> configurations = {
      tangent(0.0113, -0.0207, 0.0153, 0.02, -0.03, 0.1),
      tangent(0.1037, 0.0541, -0.0529, 0.6, -0.2, 0.4),
      tangent(0.4513, 0.1029, 0.2037, 0.0, 0.0, 3.0),
      tangent(0.0031, 0.0047, -0.0813, 0.05, 0.1, -0.2),
      tangent(0.2019, -0.3011, -0.2473, -0.3, 0.5, 1.0),
  };
  bool found = false;
  objectives_.forEach([&](ObjectiveId id, const auto& objective, double, bool) {
    if (id != GetParam()) return;
    found = true;
    testing_common::GradientCheck worst;
    int worst_configuration = -1;
    double largest_gradient = 0;
    for (size_t c = 0; c < configurations.size(); ++c) {
      const testing_common::GradientCheck check =
          testing_common::checkGradient(objective, moved_, configurations[c]);
      largest_gradient = std::max(largest_gradient, check.analytic.norm());
      if (worst_configuration < 0 || check.worst_relative_error > worst.worst_relative_error) {
        worst = check;
        worst_configuration = static_cast<int>(c);
      }
    }
    // h = 1e-6 central differences: truncation O(h²) and roundoff ε·cost/h ≈ 1e-10 relative for
    // smooth costs. Occupancy and delta-min-distance are piecewise trilinear in the points (SDF
    // interpolant on float voxel values): exact within cells, so the same bound holds unless a
    // point sits within h of a cell face where the interpolant's gradient jumps; none does here.
    EXPECT_LT(worst.worst_relative_error, 1e-5) << kObjectiveNames[id] << " at configuration "
                                                << worst_configuration << ": " << worst.describe();
    EXPECT_GT(largest_gradient, 0.1)
        << kObjectiveNames[id] << ": no configuration exercises the gradient";
  });
  EXPECT_TRUE(found);
}

INSTANTIATE_TEST_SUITE_P(EveryObjective, ObjectiveGradientTest,
                         ::testing::Range(0, static_cast<int>(kObjectiveCount)),
                         [](const ::testing::TestParamInfo<int>& test) {
                           return std::string(kObjectiveNames[test.param]);
                         });

}  // namespace
}  // namespace augment
