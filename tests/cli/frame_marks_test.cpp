// The marks a frame draws, against the independent exact oracle (tests/common/exact_geometry.h:
// brute-force triangle distances, no FCL, no SDF grid): the red tube segments are exactly the
// newly penetrating ones, and the contact marks are the rope points in contact, with the support
// class of the face they touch. The frames need no GL context (layers build on first draw).
#include <gtest/gtest.h>

#include "augment/solver.h"
#include "common/exact_geometry.h"
#include "common/run_command.h"
#include "pipeline/run_data.h"
#include "viz/frame_scene.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::sourceDir;
using testing_common::testCacheDir;

// The oracle's tube depth is within [depth, depth + spacing / 2] of the truth and the product's
// within kTubeSampleSpacing / 2: a segment nearer than this to its limit may go either way.
constexpr double kDepthSlack = 5e-4;

// One run per solver, made once: the paper solver's ropes penetrate, the contact solver's do not.
class FrameMarks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = testing_common::freshDir("frame_marks");
    for (const char* solver : {"paper", "contact"}) {
      const auto r =
          runAugscope({"augment", (sourceDir() / "assets/examples/draped_engine.json").string(),
                       "-n", "8", "--seed", "0", "--solver", solver, "--no-trace", "--no-resim",
                       "--cache", testCacheDir(), "--out", (root_ / solver).string()});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static pipeline::RunData load(const std::string& solver) {
    return pipeline::loadRunData({(root_ / solver).string(), "", "", testCacheDir()});
  }
  static fs::path root_;
};
fs::path FrameMarks::root_;

TEST_F(FrameMarks, RedSegmentsAreTheNewlyPenetratingOnes) {
  int marked = 0, checked = 0;
  for (const char* solver : {"paper", "contact"}) {
    const pipeline::RunData data = load(solver);
    const augment::Scene& scene = data.resources->scene;
    const auto oracle = testing_common::ExactEnvironment::fromScene(scene);
    const double radius = scene.rope.radius;
    const double tolerance = scene.acceptance.max_tube_penetration;
    viz::FrameScene frame(data);
    for (const augment::AugmentationResult& r : data.run.augmentations) {
      frame.show({&r, -1, std::nullopt}, {});
      const std::vector<augment::TubePenetration>& red = frame.marks().penetrations;
      marked += static_cast<int>(red.size());
      for (size_t s = 0; s < r.augmented.states.size(); ++s) {
        const augment::Points& rope = r.augmented.states[s].rope;
        const augment::Points& before = data.original.states[s].rope;
        for (size_t j = 0; j + 1 < rope.size(); ++j) {
          const double allowed =
              std::max(0.0, oracle.tubeDepth(before[j], before[j + 1], radius)) + tolerance;
          const double depth = oracle.tubeDepth(rope[j], rope[j + 1], radius);
          const bool is_red = std::any_of(red.begin(), red.end(), [&](const auto& p) {
            return p.state == static_cast<int>(s) && p.segment == static_cast<int>(j);
          });
          if (std::abs(depth - allowed) < kDepthSlack) continue;
          ++checked;
          EXPECT_EQ(is_red, depth > allowed)
              << "aug " << r.index << " state " << s << " segment " << j << ": oracle depth "
              << depth * 1e3 << " mm, allowed " << allowed * 1e3 << " mm";
        }
      }
    }
  }
  EXPECT_GE(marked, 10);                        // the paper solver's ropes do sink into the engine
  EXPECT_GE(checked, 2 * 8 * 4 * 24 * 9 / 10);  // few are too near their limit to judge
}

TEST_F(FrameMarks, AcceptedRopesShowNoPenetration) {
  const pipeline::RunData data = load("contact");
  viz::FrameScene frame(data);
  int accepted = 0;
  for (const augment::AugmentationResult& r : data.run.augmentations) {
    if (!r.accepted()) continue;
    ++accepted;
    frame.show({&r, -1, std::nullopt}, {});
    EXPECT_TRUE(frame.marks().penetrations.empty()) << "aug " << r.index;
  }
  EXPECT_GE(accepted, 4);
}

// The oracle's outward normal at p: the central-difference gradient of its signed distance.
Eigen::Vector3d oracleNormal(const testing_common::ExactEnvironment& oracle,
                             const Eigen::Vector3d& p) {
  constexpr double h = 1e-4;
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
    g[k] = (oracle.signedDistance(p + e) - oracle.signedDistance(p - e)) / (2 * h);
  }
  return g.normalized();
}

TEST_F(FrameMarks, ContactsAreThePointsInContactWithTheirSupport) {
  const pipeline::RunData data = load("contact");
  const augment::Scene& scene = data.resources->scene;
  const auto oracle = testing_common::ExactEnvironment::fromScene(scene);
  const double threshold = augment::exactSettings(scene).threshold;
  const double bound = augment::gridErrorBound(data.resources->sdf);
  viz::FrameScene frame(data);
  viz::ViewOptions options;
  options.contacts = true;
  int contacts = 0, classified = 0, originals = 0;
  for (const augment::AugmentationResult& r : data.run.augmentations) {
    frame.show({&r, -1, std::nullopt}, options);
    const viz::FrameMarks& marks = frame.marks();
    originals += static_cast<int>(marks.original_contacts.size());
    for (size_t s = 0; s < r.augmented.states.size(); ++s) {
      const augment::Points& rope = r.augmented.states[s].rope;
      for (size_t i = 0; i < rope.size(); ++i) {
        const double d = oracle.signedDistance(rope[i]);
        const auto mark = std::find_if(marks.contacts.begin(), marks.contacts.end(), [&](auto& m) {
          return m.state == static_cast<int>(s) && m.point == static_cast<int>(i);
        });
        // The grid decides contact; it is within `bound` of the exact distance.
        if (d < threshold - bound) {
          EXPECT_NE(mark, marks.contacts.end()) << s << "," << i;
        }
        if (d > threshold + bound) {
          EXPECT_EQ(mark, marks.contacts.end()) << s << "," << i;
        }
        if (mark == marks.contacts.end()) continue;
        ++contacts;
        // The class, where the face is clearly one (not at an edge, not near the class limits).
        const Eigen::Vector3d n = oracleNormal(oracle, rope[i]);
        if (d <= 0 || std::abs(std::abs(n.z()) - viz::kSupportCos) < 0.2) continue;
        if (n.dot(mark->normal_W) < 0.95) continue;  // an edge or corner: the grid rounds it
        ++classified;
        EXPECT_EQ(mark->support, viz::supportOf(n)) << "aug " << r.index << " " << s << "," << i;
      }
    }
  }
  EXPECT_GE(contacts, 40);  // the rope lies on the engine in every state
  EXPECT_GE(classified, 20);
  EXPECT_GE(originals, 8 * 10);
}

// Gained and lost contacts, point by point against the original. This checks the bookkeeping, so
// contact is decided by the rule the marks use (SDF grid below θ; the geometry is checked above).
TEST_F(FrameMarks, GainedAndLostContactsAreThoseTheOriginalDidNotOrDidHave) {
  const pipeline::RunData data =
      load("paper");  // its ropes leave the engine top and touch new faces
  const double threshold = augment::exactSettings(data.resources->scene).threshold;
  const auto contact = [&](const Eigen::Vector3d& p) {
    return data.resources->sdf.value(p) < threshold ? 1 : -1;
  };
  viz::FrameScene frame(data);
  viz::ViewOptions options;
  options.contacts = true;
  int gained = 0, lost = 0;
  for (const augment::AugmentationResult& r : data.run.augmentations) {
    frame.show({&r, -1, std::nullopt}, options);
    const viz::FrameMarks& marks = frame.marks();
    for (size_t s = 0; s < r.augmented.states.size(); ++s) {
      for (size_t i = 0; i < r.augmented.states[s].rope.size(); ++i) {
        const Eigen::Vector3d& p = r.augmented.states[s].rope[i];
        const int before = contact(data.original.states[s].rope[i]), now = contact(p);
        const auto mark = std::find_if(marks.contacts.begin(), marks.contacts.end(), [&](auto& m) {
          return m.state == static_cast<int>(s) && m.point == static_cast<int>(i);
        });
        const bool is_lost = std::find(marks.lost.begin(), marks.lost.end(), p) != marks.lost.end();
        EXPECT_EQ(is_lost, before > 0 && now < 0) << "aug " << r.index << " " << s << "," << i;
        if (now > 0) {
          ASSERT_NE(mark, marks.contacts.end());
          EXPECT_EQ(mark->gained, before < 0) << "aug " << r.index << " " << s << "," << i;
        }
        gained += now > 0 && before < 0;
        lost += is_lost;
      }
    }
  }
  EXPECT_GE(gained, 5);
  EXPECT_GE(lost, 20);
}

}  // namespace
