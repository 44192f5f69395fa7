// solver: parts 1 and 2 and the acceptance check on the synthetic box-on-a-floor task (analytic
// SDF, no robot): free-space targets are reached exactly, projections hold, draped augmentations
// keep their contact, outputs are rigid, results are deterministic per seed, the trace redraws.
#include "augment/solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "augment/contact_solver.h"
#include "augment/gaussian.h"
#include "augment/seeds.h"
#include "common/synthetic_scene.h"

namespace augment {
namespace {

RigidTransform tangent(double tx, double ty, double tz, double wx, double wy, double wz) {
  Vector6d xi;
  xi << tx, ty, tz, wx, wy, wz;
  return RigidTransform::fromTangent(xi);
}

class SolverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sdf_ = testing_common::syntheticSdf();
    scene_ = testing_common::syntheticScene();
    scene_.solver.kind = SolverKind::kPaper;  // these tests are of the paper's solver
  }
  AugmentationProblem problem(const Example& example) const {
    return AugmentationProblem(scene_, sdf_, nullptr, example);
  }
  SignedDistanceField sdf_;
  Scene scene_;
};

TEST_F(SolverTest, FreeSpaceTargetIsReachedExactly) {
  scene_.workspace.min = Eigen::Vector3d(-0.8, 0.0, -0.1);
  scene_.workspace.max = Eigen::Vector3d(0.8, 1.6, 0.9);
  // Delta-min-distance off: in free space it is the one active term (it holds the closest approach
  // to the box, see the next test).
  scene_.weights[kDeltaMinDistanceObjective] = 0;
  const AugmentationProblem p = problem(testing_common::syntheticExample(/*lift=*/0.2));
  const RigidTransform target = tangent(0.2, -0.1, 0.1, 0.1, -0.1, 0.5);
  Trace trace;
  const RigidTransform X = solveTransform(p, target, &trace);
  EXPECT_LT(distance(X, target), 1e-12);
  // Nothing to project: exactly one target step per outer iteration, fractions 1/5 … 1/1.
  ASSERT_EQ(trace.steps.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(trace.steps[k].phase, TracePhase::kTarget);
    EXPECT_EQ(trace.steps[k].outer, k);
    EXPECT_EQ(trace.steps[k].iteration, k);
    EXPECT_DOUBLE_EQ(trace.steps[k].step_size, 1.0 / (5 - k));
  }
  // The remaining target distance shrinks linearly: after step k it is (4 − k)/5 of the start.
  const double d0 = distance(RigidTransform(), target);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(distance(trace.steps[k].X, target), d0 * (4 - k) / 5.0, 1e-12) << k;
  }
}

// Measured from the recorded points with plain arithmetic, not the objectives' code: the rope's
// closest approach to the box and floor (their exact distance) and its summed excess beyond the
// workspace box, over every rope point of every state moved by X (p' = R (p − c) + c + t).
std::vector<Eigen::Vector3d> movedRope(const AugmentationProblem& p, const RigidTransform& X) {
  std::vector<Eigen::Vector3d> points;
  for (const State& state : p.original.states)
    for (const Eigen::Vector3d& q : state.rope) points.push_back(X.apply(q, p.moved.centroid));
  return points;
}
double closestApproach(const std::vector<Eigen::Vector3d>& rope) {
  double d = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& q : rope) d = std::min(d, testing_common::syntheticDistance(q));
  return d;
}
double workspaceExcess(const std::vector<Eigen::Vector3d>& rope, const Aabb& workspace) {
  double total = 0;
  for (const Eigen::Vector3d& q : rope) {
    total += (q - workspace.max).cwiseMax(0).sum() + (workspace.min - q).cwiseMax(0).sum();
  }
  return total;
}

TEST_F(SolverTest, FreeSpaceKeepsTheClosestApproach) {
  scene_.workspace.min = Eigen::Vector3d(-0.8, 0.0, -0.1);
  scene_.workspace.max = Eigen::Vector3d(0.8, 1.6, 0.9);
  const AugmentationProblem p = problem(testing_common::syntheticExample(0.2));
  // Toward the box: its closest point would come 0.12 m closer without the term.
  const RigidTransform target = tangent(0.0, 0.0, -0.12, 0.0, 0.0, 0.2);
  const RigidTransform X = solveTransform(p, target, nullptr);
  const double before = closestApproach(movedRope(p, RigidTransform())),
               after = closestApproach(movedRope(p, X));
  EXPECT_GT(before - closestApproach(movedRope(p, target)), 0.05) << "the target comes closer";
  EXPECT_LT(std::abs(after - before), 0.02);
  EXPECT_LT(std::abs(after - before), scene_.acceptance.max_delta_min_distance);
}

TEST_F(SolverTest, TiltBeyondTheThresholdIsProjectedBack) {
  scene_.workspace.min = Eigen::Vector3d(-0.8, 0.0, -0.1);
  scene_.workspace.max = Eigen::Vector3d(0.8, 1.6, 0.9);
  const AugmentationProblem p = problem(testing_common::syntheticExample(0.2));
  const RigidTransform X = solveTransform(p, tangent(0, 0, 0.05, 0.6, 0, 0.3), nullptr);
  // valid = (tilt − 0.35)², descent shrinks the excess by ~2·0.3·0.95^i per step over the last 50.
  EXPECT_LT(tiltAngle(X.R), scene_.valid.max_tilt + 0.01);
  EXPECT_GT(tiltAngle(X.R), scene_.valid.max_tilt - 0.01) << "projected, not over-corrected";
}

TEST_F(SolverTest, BboxProjectsTheRopeBackIntoTheWorkspace) {
  const AugmentationProblem p = problem(testing_common::syntheticExample(0.2));
  // +0.45 m in x would put points up to x = 0.85, beyond s+ = 0.7.
  const RigidTransform X = solveTransform(p, tangent(0.45, 0, 0, 0, 0, 0), nullptr);
  EXPECT_GT(workspaceExcess(movedRope(p, tangent(0.45, 0, 0, 0, 0, 0)), scene_.workspace), 0.5);
  EXPECT_LT(workspaceExcess(movedRope(p, X), scene_.workspace),
            scene_.acceptance.max_bbox_violation);
  EXPECT_GT(X.t.x(), 0.2) << "moved toward the target as far as the workspace allows";
}

// The contact solver at the workspace's +x face: without slides it stops where the straight path
// leaves the workspace; with them it keeps the target's y motion, which the face does not block.
// (Δd− weighs nothing here: it would trade some of the y motion for height over the box.)
TEST_F(SolverTest, ContactSolverSlidesAlongTheWorkspaceEdge) {
  scene_.weights[kDeltaMinDistanceObjective] = 0;
  const AugmentationProblem p = problem(testing_common::syntheticExample(0.2));  // free space
  const RigidTransform target = tangent(0.6, 0.25, 0, 0, 0, 0);
  ContactSolverSettings stop, slide;
  stop.slides = 0;
  slide.slides = 3;
  const RigidTransform X_stop = solveTransformKeepingContacts(p, target, nullptr, stop);
  const RigidTransform X_slide = solveTransformKeepingContacts(p, target, nullptr, slide);
  for (const RigidTransform& X : {X_stop, X_slide}) {
    EXPECT_LE(workspaceExcess(movedRope(p, X), scene_.workspace),
              scene_.acceptance.max_bbox_violation);
    EXPECT_GT(X.t.x(), 0.25) << "as far toward +x as the workspace allows";
    EXPECT_LT(X.t.x(), 0.33);
  }
  EXPECT_LT(X_stop.t.y(), 0.2) << "the straight path's share of y at the face";
  EXPECT_GT(X_slide.t.y(), 0.24) << "the slide keeps the y motion to the target's 0.25";
  EXPECT_NEAR(X_slide.t.z(), 0, 0.01);
}

TEST_F(SolverTest, DrapedAugmentationsThatAreAcceptedKeepTheirContact) {
  const AugmentationProblem p = problem(testing_common::syntheticExample());
  const double theta = scene_.rope.radius + scene_.occupancy.contact_margin;
  int accepted = 0;
  for (int i = 0; i < 40; ++i) {
    const AugmentationResult r = optimizeAugmentation(p, augmentationSeed(1, "drape", i, 0), false);
    ASSERT_NE(r.status, AugmentationStatus::kNotRun);
    EXPECT_EQ(r.reasons.empty(), r.accepted()) << r.describe("drape");
    if (!r.accepted()) continue;
    ++accepted;
    EXPECT_LE(r.check.occupancy.flips(), scene_.acceptance.max_occupancy_flips);
    EXPECT_EQ(r.check.occupancy.penetrations, 0);
    // Still touching the box: count densified points of state 0 within θ.
    const TransformedPoints q(p.moved, r.final);
    int touching = 0;
    for (int k = 0; k < p.moved.layout.densePerState(); ++k) {
      touching += testing_common::syntheticDistance(q.points[k]) < theta;
    }
    EXPECT_GE(touching, 30) << r.describe("drape");
  }
  EXPECT_GE(accepted, 10) << "of 40";
}

TEST_F(SolverTest, AugmentedExamplesAreRigidMotionsOfTheOriginal) {
  const Example original = testing_common::syntheticExample();
  const AugmentationProblem p = problem(original);
  AugmentSettings settings;
  settings.count = 8;
  settings.seed = 7;
  settings.trace = false;
  for (const AugmentationResult& r : augmentExample(p, settings)) {
    std::vector<Eigen::Vector3d> before, after;
    for (size_t s = 0; s < original.states.size(); ++s) {
      for (size_t i = 0; i < original.states[s].rope.size(); ++i) {
        before.push_back(original.states[s].rope[i]);
        after.push_back(r.augmented.states[s].rope[i]);
      }
      for (int k = 0; k < 2; ++k) {
        before.push_back(original.states[s].grippers[k]);
        after.push_back(r.augmented.states[s].grippers[k]);
      }
    }
    for (int k = 0; k < 2; ++k) {
      before.push_back(original.actions[0].grippers[k]);
      after.push_back(r.augmented.actions[0].grippers[k]);
    }
    double worst = 0;
    for (size_t a = 0; a < before.size(); ++a) {
      for (size_t b = a + 1; b < before.size(); ++b) {
        const double d0 = (before[a] - before[b]).norm();
        if (d0 == 0) continue;  // grippers coincide with rope ends here
        worst = std::max(worst, std::abs((after[a] - after[b]).norm() - d0) / d0);
      }
    }
    EXPECT_LT(worst, 1e-9) << r.describe(original.name);
    EXPECT_EQ(r.augmented.name,
              original.name + (r.index < 10 ? "_aug_00" : "_aug_0") + std::to_string(r.index));
  }
}

TEST_F(SolverTest, IdenticalSeedsGiveIdenticalResults) {
  const AugmentationProblem p = problem(testing_common::syntheticExample());
  AugmentSettings settings;
  settings.count = 6;
  settings.seed = 42;
  const std::vector<AugmentationResult> a = augmentExample(p, settings);
  const std::vector<AugmentationResult> b = augmentExample(p, settings);
  settings.trace = false;
  const std::vector<AugmentationResult> untraced = augmentExample(p, settings);
  settings.seed = 43;
  const std::vector<AugmentationResult> c = augmentExample(p, settings);
  ASSERT_EQ(a.size(), 6u);
  std::set<std::uint64_t> seeds;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_EQ(a[i].final.tangent(), b[i].final.tangent()) << "bitwise equal";
    EXPECT_EQ(a[i].status, b[i].status);
    EXPECT_EQ(a[i].trace.steps.size(), b[i].trace.steps.size());
    EXPECT_EQ(a[i].final.tangent(), untraced[i].final.tangent()) << "the trace changes nothing";
    EXPECT_TRUE(untraced[i].trace.steps.empty());
    EXPECT_NE(a[i].target.tangent(), c[i].target.tangent()) << "another run seed, other targets";
    seeds.insert(a[i].seed);
  }
  EXPECT_EQ(seeds.size(), a.size()) << "every augmentation has its own seed";
}

TEST_F(SolverTest, TraceRedrawsEveryStep) {
  const AugmentationProblem p = problem(testing_common::syntheticExample());
  const AugmentationResult r = optimizeAugmentation(p, 12345, true);
  const std::vector<TraceStep>& steps = r.trace.steps;
  ASSERT_GE(steps.size(), 3u);
  ObjectiveSet objectives = p.objectives;
  objectives.target = TargetObjective(r.target);
  int descents = 0;
  for (size_t i = 0; i < steps.size(); ++i) {
    const TraceStep& s = steps[i];
    EXPECT_EQ(s.iteration, static_cast<int>(i));
    // What a renderer does: rebuild the points from the tangent and re-evaluate.
    Evaluation eval;
    evaluateObjectives(objectives,
                       TransformedPoints(p.moved, RigidTransform::fromTangent(s.X.tangent())), true,
                       &eval);
    for (int id = 0; id < kObjectiveCount; ++id) {
      EXPECT_NEAR(eval.values[id].cost, s.objectives[id].cost, 1e-9)
          << i << " " << kObjectiveNames[id];
    }
    if (s.phase == TracePhase::kDescent) {
      ++descents;
      // A projected gradient step from the previous step: X ← perturbLeft(X, −α clip(g)), g the
      // weighted descent gradient there.
      Vector6d g = Vector6d::Zero();
      for (int id = 0; id < kObjectiveCount; ++id) {
        if (kObjectiveInDescent[id])
          g += objectives.weights[id] * steps[i - 1].objectives[id].gradient;
      }
      for (int a = 0; a < 6; ++a) {
        const double clip =
            a < 3 ? scene_.solver.gradient_clip_translation : scene_.solver.gradient_clip_rotation;
        g[a] = std::clamp(g[a], -clip, clip);
      }
      EXPECT_LT(distance(perturbLeft(steps[i - 1].X, -s.step_size * g), s.X), 1e-15);
      EXPECT_EQ(s.contributions.size(), eval.contributions.size());
    }
  }
  EXPECT_EQ(steps[steps.size() - 2].phase, TracePhase::kIk);
  EXPECT_EQ(steps.back().phase, TracePhase::kCheck);
  EXPECT_LT(distance(steps.back().X, r.final), 1e-15);
  // The draped rope under a random target loses or gains contact on the way: descent steps exist.
  EXPECT_GT(descents, 0);
}

TEST_F(SolverTest, AttemptsRedrawRejectedAugmentations) {
  // A tight flip limit rejects most draws.
  scene_.acceptance.max_occupancy_flips = 0;
  const AugmentationProblem p = problem(testing_common::syntheticExample());
  AugmentSettings one;
  one.count = 12;
  one.seed = 3;
  one.trace = false;
  AugmentSettings many = one;
  many.attempts = 6;
  const std::vector<AugmentationResult> a = augmentExample(p, one);
  const std::vector<AugmentationResult> b = augmentExample(p, many);
  int accepted_one = 0, accepted_many = 0, retried = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    accepted_one += a[i].accepted();
    accepted_many += b[i].accepted();
    EXPECT_EQ(a[i].attempt, 0);
    if (b[i].attempt > 0) {
      ++retried;
      EXPECT_EQ(b[i].seed, augmentationSeed(3, p.original.name, static_cast<int>(i), b[i].attempt));
    }
    if (a[i].accepted()) {
      EXPECT_EQ(b[i].attempt, 0) << "accepted first draws are kept";
    }
  }
  EXPECT_GT(retried, 0);
  EXPECT_GT(accepted_many, accepted_one);
}

TEST_F(SolverTest, RejectionsNameTheirReasons) {
  scene_.acceptance.max_delta_min_distance = 1e-6;
  scene_.acceptance.max_occupancy_flips = 0;
  const AugmentationProblem p = problem(testing_common::syntheticExample());
  const AugmentationResult r = optimizeAugmentation(p, 99, false);
  ASSERT_EQ(r.status, AugmentationStatus::kRejected);
  bool dmin = false;
  for (const std::string& reason : r.reasons) dmin |= reason.rfind("delta_min_distance: ", 0) == 0;
  EXPECT_TRUE(dmin) << r.describe("x");
  EXPECT_NE(r.describe("drape").find("seed 0x"), std::string::npos);
  EXPECT_EQ(AugmentationResult().reasons, std::vector<std::string>{"not run"});
}

TEST_F(SolverTest, GaussianBaselineNoisesEveryDimensionAndIsChecked) {
  const AugmentationProblem p = problem(testing_common::syntheticExample());
  const double sigma = scene_.solver.gaussian_sigma_position;
  const AugmentationResult r = gaussianAugmentation(p, 5, true);
  EXPECT_NE(r.status, AugmentationStatus::kNotRun);
  double sum2 = 0;
  int n = 0;
  for (size_t s = 0; s < p.original.states.size(); ++s) {
    for (size_t i = 0; i < p.original.states[s].rope.size(); ++i) {
      sum2 += (r.augmented.states[s].rope[i] - p.original.states[s].rope[i]).squaredNorm();
      n += 3;
    }
  }
  // 150 samples of N(0, σ²): the sample σ is within ±15% with overwhelming probability.
  EXPECT_NEAR(std::sqrt(sum2 / n), sigma, 0.15 * sigma);
  EXPECT_NE(r.augmented.actions[0].grippers[0], p.original.actions[0].grippers[0]);
  // Independent noise on a rope resting on the box flips contacts far beyond the limit.
  EXPECT_EQ(r.status, AugmentationStatus::kRejected);
  ASSERT_EQ(r.trace.steps.size(), 1u);
  EXPECT_EQ(r.trace.steps[0].phase, TracePhase::kCheck);
}

TEST(Seeds, AreFixedByTheHashNotByThePlatform) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(splitmix64(0), 0xe220a8397b1dcdafull);
  EXPECT_NE(augmentationSeed(0, "a", 0, 0), augmentationSeed(0, "a", 0, 1));
  EXPECT_NE(augmentationSeed(0, "a", 0, 0), augmentationSeed(0, "a", 1, 0));
  EXPECT_NE(augmentationSeed(0, "a", 0, 0), augmentationSeed(0, "b", 0, 0));
  // std::mt19937_64's 10000th output is fixed by the standard; our mapping takes its top 53 bits.
  Rng rng(5489);
  for (int i = 0; i < 9999; ++i) rng.uniform01();
  EXPECT_EQ(rng.uniform01(), static_cast<double>(9981545732273789042ull >> 11) * 0x1.0p-53);
}

TEST(Seeds, DrawTargetIsUniformWithinTheBounds) {
  TransformBounds bounds;
  Eigen::Array<double, 6, 1> lo = Eigen::Array<double, 6, 1>::Constant(1e9), hi = -lo,
                             mean = 0 * lo;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Vector6d xi = drawTarget(bounds, splitmix64(i)).tangent();
    lo = lo.min(xi.array());
    hi = hi.max(xi.array());
    mean += xi.array() / n;
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_GT(lo[a], -0.25 - 1e-12);
    EXPECT_LT(hi[a], 0.25);
    EXPECT_LT(lo[a], -0.24);
    EXPECT_GT(hi[a], 0.24);
    EXPECT_NEAR(mean[a], 0.0, 0.02);  // σ of the mean: 0.25/√3/√2000 ≈ 0.003
  }
  for (int a = 3; a < 6; ++a) {
    EXPECT_GT(lo[a], -0.5 - 1e-12);
    EXPECT_LT(hi[a], 0.5 + 1e-12);
    EXPECT_NEAR(mean[a], 0.0, 0.04);
  }
}

}  // namespace
}  // namespace augment
