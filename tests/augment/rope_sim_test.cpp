// Tests of the rope simulator against SDFs filled from analytic functions (a plane, a box).
#include "augment/rope_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>

#include "augment/recording_script.h"
#include "common/analytic_sdf.h"

namespace augment {
namespace {

using testing_common::analyticSdf;
using testing_common::boxDistance;

SignedDistanceField floorSdf() {  // the plane z = 0, solid below
  return analyticSdf({-1, -1, -0.2}, {1, 1, 1.2}, 0.02,
                     [](const Eigen::Vector3d& p) { return p.z(); });
}

SignedDistanceField boxOnFloorSdf() {  // a 0.2 x 0.4 x 0.2 box standing on the plane z = 0
  const Eigen::Vector3d centre(0, 0, 0.1), half(0.1, 0.2, 0.1);
  return analyticSdf({-0.6, -0.4, -0.1}, {0.6, 0.4, 0.8}, 0.01, [&](const Eigen::Vector3d& p) {
    return std::min(boxDistance(p, centre, half), p.z());
  });
}

Points straightRope(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int n = 25) {
  Points rope;
  for (int i = 0; i < n; ++i) rope.push_back(a + (b - a) * (static_cast<double>(i) / (n - 1)));
  return rope;
}

double maxStrain(const Points& rope, double rest) {
  double strain = 0;
  for (size_t i = 0; i + 1 < rope.size(); ++i) {
    strain = std::max(strain, std::abs((rope[i + 1] - rope[i]).norm() / rest - 1));
  }
  return strain;
}

// Half-sag of a catenary of length `length` hung between two points at the same height `span`
// apart: solve a sinh(span / 2a) = length / 2 for a by bisection, sag = a (cosh(span / 2a) - 1).
double catenarySag(double span, double length) {
  double lo = 1e-3, hi = 10;
  for (int i = 0; i < 200; ++i) {
    const double a = 0.5 * (lo + hi);
    if (a * std::sinh(span / (2 * a)) > length / 2) {
      lo = a;
    } else {
      hi = a;
    }
  }
  const double a = 0.5 * (lo + hi);
  return a * (std::cosh(span / (2 * a)) - 1);
}

TEST(RopeSim, HangingRopeSagsSymmetricallyLikeACatenary) {
  const SignedDistanceField sdf = floorSdf();
  const RopeSimSettings settings;
  const Points start = straightRope({-0.4, 0, 0.8}, {0.4, 0, 0.8});
  Action action;
  action.grippers = {Eigen::Vector3d(-0.25, 0, 0.8), Eigen::Vector3d(0.25, 0, 0.8)};
  RopeSimSummary summary;
  const Points rope =
      simulateAction(sdf, settings, start, {start[0], start[24]}, action, {0, 24}, &summary);
  ASSERT_TRUE(summary.ran);
  EXPECT_TRUE(summary.settled) << summary.message();
  EXPECT_EQ(summary.stats.contacts, 0);

  // Pins are exact.
  EXPECT_EQ(rope[0], action.grippers[0]);
  EXPECT_EQ(rope[24], action.grippers[1]);
  // Mirror symmetry about x = 0 (Gauss-Seidel sweeps are not exactly symmetric: 1 mm).
  for (int i = 0; i < 25; ++i) {
    EXPECT_NEAR(rope[i].x(), -rope[24 - i].x(), 1e-3) << "point " << i;
    EXPECT_NEAR(rope[i].z(), rope[24 - i].z(), 1e-3) << "point " << i;
    EXPECT_NEAR(rope[i].y(), 0.0, 1e-9) << "point " << i;
  }
  // The middle is the lowest point, at the catenary's depth (a 25-point chain with soft bending:
  // within 1 cm of the continuous catenary's 28 cm).
  for (int i = 0; i < 25; ++i) EXPECT_GE(rope[i].z(), rope[12].z() - 1e-9);
  const double sag = 0.8 - rope[12].z();
  EXPECT_NEAR(sag, catenarySag(0.5, 0.8), 0.01);
  EXPECT_LT(maxStrain(rope, 0.8 / 24), 0.05);
  EXPECT_LE(summary.stats.max_strain, settings.length_tolerance + 1e-12);
}

TEST(RopeSim, RopeDroppedOnAPlaneRestsOnIt) {
  const SignedDistanceField sdf = floorSdf();
  const RopeSimSettings settings;
  // A U of 0.8 m in the horizontal plane 15 cm up; the grippers then lower its ends to the plane.
  const Points start = ropeFromPolyline(
      {{-0.15, 0, 0.15}, {-0.15, 0.25, 0.15}, {0.15, 0.25, 0.15}, {0.15, 0, 0.15}}, 25, 0.8);
  Action action;
  action.grippers = {Eigen::Vector3d(-0.15, 0, settings.radius),
                     Eigen::Vector3d(0.15, 0, settings.radius)};
  RopeSimSummary summary;
  const Points rope =
      simulateAction(sdf, settings, start, {start[0], start[24]}, action, {0, 24}, &summary);
  EXPECT_TRUE(summary.settled) << summary.message();
  for (int i = 0; i < 25; ++i) {
    const double d = sdf.value(rope[i]);
    // Resting: the rope's surface touches the plane (2 mm), and nothing is 5 mm deep.
    EXPECT_NEAR(d, settings.radius, 2e-3) << "point " << i;
    EXPECT_GT(d, settings.radius - 5e-3) << "point " << i;
  }
  EXPECT_EQ(summary.stats.contacts, 25);
  EXPECT_LT(maxStrain(rope, 0.8 / 24), 0.05);
  // Friction kept the U open: the far side is still about 25 cm away.
  EXPECT_GT(rope[12].y(), 0.2);
}

TEST(RopeSim, RopeDrapedOverABoxStaysOutsideIt) {
  const SignedDistanceField sdf = boxOnFloorSdf();
  const RopeSimSettings settings;
  // Held 10 cm above the box's top, the ends 45 cm apart: the middle lies on the top, the sides
  // hang down past its edges.
  const Points start = straightRope({-0.4, 0, 0.3}, {0.4, 0, 0.3});
  Action action;
  action.grippers = {Eigen::Vector3d(-0.225, 0, 0.3), Eigen::Vector3d(0.225, 0, 0.3)};
  RopeSimSummary summary;
  const Points rope =
      simulateAction(sdf, settings, start, {start[0], start[24]}, action, {0, 24}, &summary);
  EXPECT_TRUE(summary.settled) << summary.message();
  EXPECT_NEAR(sdf.value(rope[12]), settings.radius, 2e-3);  // resting on the top
  EXPECT_NEAR(rope[12].z(), 0.2 + settings.radius, 2e-3);
  EXPECT_GE(summary.stats.contacts, 3);
  EXPECT_GT(summary.stats.min_sdf, settings.radius - 5e-3) << summary.message();
  EXPECT_LT(summary.stats.max_strain, 0.05);
}

TEST(RopeSim, EnergyDecaysOnceTheGrippersStop) {
  const SignedDistanceField sdf = floorSdf();
  const RopeSimSettings settings;
  RopeSimulator sim(sdf, settings, {0, 24});
  // A taut rope released by moving the grippers together quickly: it swings and whips.
  sim.reset(straightRope({-0.4, 0, 0.5}, {0.4, 0, 0.5}));
  for (int s = 1; s <= 100; ++s) {
    const double f = s / 100.0;
    sim.step({Eigen::Vector3d(-0.4 + 0.3 * f, 0, 0.5), Eigen::Vector3d(0.4 - 0.3 * f, 0, 0.5)});
  }
  const auto energy = [&] { return sim.kineticEnergy() + sim.potentialEnergy(); };
  const double e0 = energy();
  double max_speed = 0;
  for (int s = 0; s < 1500; ++s) {
    sim.step(sim.grippers());
    // Damping and projection only remove energy: 1 mJ of slack for the gravity-step error.
    ASSERT_LE(energy(), e0 + 1e-3) << "step " << s;
    max_speed = std::max(max_speed, sim.maxSpeed());
  }
  EXPECT_LT(max_speed, 5.0);
  EXPECT_LT(sim.kineticEnergy(), 1e-5);
  EXPECT_LT(sim.maxStrain(), 0.05);
}

TEST(RopeSim, StartingDeepInsideIsPushedOutWithoutExploding) {
  const SignedDistanceField sdf = floorSdf();
  const RopeSimSettings settings;
  // The middle of the rope starts 3 cm under the floor.
  Points start =
      ropeFromPolyline({{-0.3, 0, 0.1}, {-0.2, 0, -0.03}, {0.2, 0, -0.03}, {0.3, 0, 0.1}}, 25, 0.8);
  RopeSimSummary summary;
  const Points rope = settleRope(sdf, settings, start, {0, 24}, 3.0, &summary);
  EXPECT_TRUE(summary.settled) << summary.message();
  EXPECT_GT(summary.stats.min_sdf, settings.radius - 5e-3) << summary.message();
  for (const Eigen::Vector3d& p : rope) EXPECT_LT(p.norm(), 1.0);
}

TEST(RopeSim, IsDeterministic) {
  const SignedDistanceField sdf = boxOnFloorSdf();
  const RopeSimSettings settings;
  const Points start = straightRope({-0.4, 0.05, 0.35}, {0.4, -0.05, 0.3});
  Action action;
  action.grippers = {Eigen::Vector3d(-0.2, 0.1, 0.25), Eigen::Vector3d(0.25, -0.1, 0.3)};
  const Points a = simulateAction(sdf, settings, start, {start[0], start[24]}, action, {0, 24});
  const Points b = simulateAction(sdf, settings, start, {start[0], start[24]}, action, {0, 24});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::memcmp(a[i].data(), b[i].data(), sizeof(double) * 3), 0) << "point " << i;
  }
  // The result moved: the test would be empty if nothing happened.
  EXPECT_GT((a[12] - start[12]).norm(), 0.05);
}

TEST(RopeSim, HeldIndicesFromTheSceneArePinned) {
  const SignedDistanceField sdf = floorSdf();
  const RopeSimSettings settings;
  const Points start = straightRope({-0.4, 0, 0.6}, {0.4, 0, 0.6});
  Action action;
  action.grippers = {Eigen::Vector3d(0.1, 0.1, 0.6), Eigen::Vector3d(-0.1, -0.1, 0.7)};
  // Gripper 0 holds point 24 and gripper 1 holds point 0.
  const Points rope = simulateAction(sdf, settings, start, {start[24], start[0]}, action, {24, 0});
  EXPECT_EQ(rope[24], action.grippers[0]);
  EXPECT_EQ(rope[0], action.grippers[1]);
  EXPECT_LT(maxStrain(rope, 0.8 / 24), 0.05);
}

// A default 25-point rope held at both ends, with `pinned` held where reset() puts them.
RopeSimulator pinnedSimulator(const SignedDistanceField& sdf, std::initializer_list<int> pinned) {
  RopeSimulator sim(sdf, RopeSimSettings{}, {0, 24});
  for (const int i : pinned) sim.pin(i);
  return sim;
}

// A pinned point stays exactly where it was through settling and the length pass, also inside
// the floor, where the collision pass would push a free point out; the points between it and a
// gripper hang from both.
TEST(RopeSim, PinnedPointsStayWhereTheyWere) {
  const SignedDistanceField sdf = floorSdf();
  const RopeSimSettings settings;
  RopeSimulator sim = pinnedSimulator(sdf, {12, 20});
  // 0.6 m between the ends for a rope of 0.8 m: the rope starts compressed and sags.
  Points start = straightRope({-0.3, 0, 0.8}, {0.3, 0, 0.8});
  start[20].z() = 0.4 * settings.radius;  // inside the floor by more than half the radius
  sim.reset(start);
  sim.settle(settings.min_settle_time, settings.max_settle_time);
  sim.projectLengths();
  const Points& rope = sim.points();
  EXPECT_EQ(rope[12], start[12]);
  EXPECT_EQ(rope[20], start[20]);
  EXPECT_EQ(rope[0], start[0]);
  EXPECT_EQ(rope[24], start[24]);
  EXPECT_LT(rope[6].z(), 0.8 - 0.05);
  for (const int i : {3, 9, 15, 22}) EXPECT_GE(rope[i].z(), settings.radius - 1e-3) << i;
}

// The length pass stops on the segments it can move: a segment between two held points whose
// length it cannot change does not keep it running to its iteration limit.
TEST(RopeSim, LengthPassIgnoresSegmentsBetweenHeldPoints) {
  const SignedDistanceField sdf = floorSdf();
  RopeSimulator sim = pinnedSimulator(sdf, {10, 11});
  // Every segment at its rest length but the held one, 20% long.
  Points start = straightRope({-0.4, 0, 0.8}, {0.4, 0, 0.8});
  for (int i = 11; i < 25; ++i) start[i].x() += 0.2 * 0.8 / 24;
  sim.reset(start);
  EXPECT_EQ(sim.projectLengths(), 0);
  EXPECT_NEAR(sim.maxStrain(), 0.2, 1e-9);  // the held segment's, reported as it is
}

TEST(RopeSim, SummaryDefaultSaysNotRun) {
  EXPECT_EQ(RopeSimSummary{}.message(), "rope simulation not run");
}

}  // namespace
}  // namespace augment
