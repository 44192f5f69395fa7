// The learning-benefit labels (augment/transition_generator.h) on situations whose answer is known
// without the simulator's help: a rope held high above the bay moves the same with or without the
// environment; a rope pulled down through the engine cannot follow the free-space model.
#include "augment/transition_generator.h"

#include <gtest/gtest.h>

#include "augment/example.h"
#include "common/bundled_bay.h"
#include "common/exact_geometry.h"
#include "common/test_scale.h"

namespace augment {
namespace {

using testing_common::bundledBay;

// A straight rope from `a` to `b`, held at its ends.
State straightRope(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int points) {
  State s;
  for (int i = 0; i < points; ++i) s.rope.push_back(a + (b - a) * double(i) / (points - 1));
  s.grippers = {s.rope.front(), s.rope.back()};
  return s;
}

TEST(TransitionLabel, AMoveHighAboveTheBayIsClose) {
  const auto& bay = bundledBay();
  const RopeSimSettings sim = ropeSimSettings(bay.scene);
  // 0.6 m apart, 1.3 m up, in front of the bay: the sagging rope stays far from every part.
  const State start = straightRope({-0.3, 0.3, 1.3}, {0.3, 0.3, 1.3}, sim.points);
  Action action;
  action.grippers = {Eigen::Vector3d(-0.25, 0.4, 1.35), Eigen::Vector3d(0.3, 0.35, 1.25)};
  const LabelledNext next = labelTransition(bay.sdf, sim, start, action, heldIndices(bay.scene));
  // The oracle: the true rope never came near the environment (exact distances to the meshes).
  const auto exact = testing_common::ExactEnvironment::fromScene(bay.scene);
  for (const Eigen::Vector3d& p : next.truth) EXPECT_GT(exact.signedDistance(p), 0.05);
  EXPECT_TRUE(next.is_close);
  EXPECT_LT(next.error, 1e-3);  // the same simulator on the same input
}

TEST(TransitionLabel, DraggingTheRopeDownThroughTheEngineIsNotClose) {
  const auto& bay = bundledBay();
  const RopeSimSettings sim = ropeSimSettings(bay.scene);
  const Example draped =
      loadExample(testing_common::sourceDir() / "assets/examples/draped_engine.json");
  const State& start = draped.states.front();
  // Both grippers 0.25 m down: in free space the rope falls through where the engine is.
  Action action;
  for (int k = 0; k < 2; ++k) action.grippers[k] = start.grippers[k] - Eigen::Vector3d(0, 0, 0.25);
  const LabelledNext next = labelTransition(bay.sdf, sim, start, action, heldIndices(bay.scene));
  const auto exact = testing_common::ExactEnvironment::fromScene(bay.scene);
  int inside = 0;  // free-space points the engine bay's solids would have stopped
  for (const Eigen::Vector3d& p : next.predicted) inside += exact.signedDistance(p) < 0;
  EXPECT_GT(inside, 3);
  EXPECT_FALSE(next.is_close);
  EXPECT_GT(next.error, kCloseThreshold);
}

// Draws are reproducible, keep the grippers and the rope as the header promises, and both labels
// occur: a property over `count` draws (at least 90% must succeed), checked by raw distances.
TEST(TransitionGenerator, DrawsAreReproducibleTwoStateExamplesWithBothLabels) {
  const auto& bay = bundledBay();
  TransitionContext context{&bay.scene, &bay.sdf, bay.robot.get(), bay.collision.get(), {}};
  for (const char* name : {"draped_engine", "hanging_free", "on_platform", "snagged_pulley"})
    for (const State& s : loadExample(testing_common::sourceDir() / "assets/examples" /
                                      (std::string(name) + ".json"))
                              .states)
      context.sources.push_back(s);
  const int count = testing_common::testScale(24, 6);
  int close = 0, drawn = 0;
  for (int i = 0; i < count; ++i) {
    std::string problem;
    const auto t = drawTransition(context, {}, 1000 + i, "t", &problem);
    if (!t) {
      EXPECT_FALSE(problem.empty()) << i;
      continue;
    }
    ++drawn;
    const Example& e = t->example;
    ASSERT_EQ(e.states.size(), 2u);
    ASSERT_EQ(e.actions.size(), 1u);
    EXPECT_EQ(e.states[1].grippers, e.actions[0].grippers);
    EXPECT_EQ(e.states[1].rope, t->next.truth);
    EXPECT_EQ(e.joint_names, bay.robot->jointNames());
    EXPECT_EQ(e.states[0].joints.size(), e.joint_names.size());
    EXPECT_LE((e.actions[0].grippers[0] - e.actions[0].grippers[1]).norm(), 0.95 * 0.8 + 1e-12);
    for (int k = 0; k < 2; ++k) {
      const double move = (e.actions[0].grippers[k] - e.states[0].grippers[k]).norm();
      EXPECT_GE(move, 0.05 - 1e-12);
      EXPECT_LE(move, 0.25 + 1e-12);
    }
    EXPECT_NEAR(t->next.error, meanPointDistance(t->next.truth, t->next.predicted), 0);
    EXPECT_EQ(e.label.at("is_close").get<bool>(), t->next.error < kCloseThreshold);
    close += t->next.is_close;
    if (i < 2) {
      const auto again = drawTransition(context, {}, 1000 + i, "t");
      EXPECT_EQ(again->example.states[1].rope, e.states[1].rope);
      EXPECT_EQ(again->example.states[0].joints, e.states[0].joints);
    }
  }
  EXPECT_GE(drawn, count * 9 / 10);
  if (count >= 24) {
    EXPECT_GE(close, 2);
    EXPECT_LE(close, count - 2);
  }
}

}  // namespace
}  // namespace augment
