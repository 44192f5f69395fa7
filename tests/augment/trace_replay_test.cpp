// The compact trace (augment/trace_file.h, trace_replay.h) on the bundled recordings: every step of
// every augmentation, written to trace.bin and replayed, has the costs, gradients and per-point
// contributions the solver had during the run, bit for bit, for both solvers and the Gaussian
// baseline; trace.bin stays under 20 KB per augmentation; a tampered or cut file is refused with
// one line naming it.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "augment/solver.h"
#include "augment/trace_file.h"
#include "augment/trace_replay.h"
#include "common/bundled_bay.h"
#include "common/run_command.h"
#include "core/input_error.h"

namespace augment {
namespace {

namespace fs = std::filesystem;

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

template <typename M>
bool sameBits(const M& a, const M& b) {
  for (int i = 0; i < a.size(); ++i)
    if (!sameBits(a.data()[i], b.data()[i])) return false;
  return true;
}

struct Written {
  fs::path dir;
  AugmentationRun run;  // as the solver produced it, traces in memory
  std::unique_ptr<AugmentationProblem> problem;
};

// Augments one bundled recording as `augscope augment` does (exact checks, collision-free IK; no
// re-simulation, which changes statuses but no trace) and writes the run.
Written augmentAndWrite(const std::string& name, Method method, SolverKind solver, int count,
                        bool contributions = true) {
  const testing_common::BundledBay& bay = testing_common::bundledBay();
  const fs::path file = testing_common::examplePath(name);
  Written w;
  w.problem = std::make_unique<AugmentationProblem>(bay.scene, bay.sdf, &*bay.robot,
                                                    loadExample(file, bay.scene.rope.points));
  w.problem->enableExactChecks(*bay.geometry, &*bay.collision);
  AugmentSettings settings;
  settings.count = count;
  settings.seed = 11;
  settings.method = method;
  settings.solver = solver;
  settings.trace = true;
  settings.trace_contributions = contributions;
  w.run.source = file;
  w.run.scene = bay.scene.file;
  w.run.example_name = w.problem->original.name;
  w.run.settings = runSettings(bay.scene, settings);
  w.run.layout = w.problem->moved.layout;
  w.run.centroid = w.problem->moved.centroid;
  w.run.augmentations = augmentExample(*w.problem, settings);
  w.dir = testing_common::freshDir("trace_replay_" + name);
  writeAugmentationOutputs(w.run, w.dir);
  return w;
}

AugmentationRun readAndReplay(const Written& w) {
  const testing_common::BundledBay& bay = testing_common::bundledBay();
  AugmentationRun back = loadAugmentations(w.dir / "augmentations.json");
  const TraceReplay replay(sceneWithRunSettings(bay.scene, back.settings), bay.sdf,
                           w.problem->moved, &*bay.robot);
  for (AugmentationResult& r : back.augmentations)
    replayTrace(replay, r, w.dir / "augmentations.json");
  return back;
}

struct Counts {
  int steps = 0, contributions = 0, robot_contributions = 0;
};

void expectBitIdentical(const AugmentationRun& solved, const AugmentationRun& back, Counts& n) {
  ASSERT_EQ(back.augmentations.size(), solved.augmentations.size());
  for (size_t a = 0; a < solved.augmentations.size(); ++a) {
    const Trace& s = solved.augmentations[a].trace;
    const Trace& t = back.augmentations[a].trace;
    ASSERT_EQ(t.steps.size(), s.steps.size()) << "augmentation " << a;
    for (size_t k = 0; k < s.steps.size(); ++k) {
      const TraceStep& x = s.steps[k];
      const TraceStep& y = t.steps[k];
      SCOPED_TRACE("augmentation " + std::to_string(a) + " step " + std::to_string(k));
      EXPECT_EQ(y.phase, x.phase);
      EXPECT_EQ(y.outer, x.outer);
      EXPECT_EQ(y.inner, x.inner);
      EXPECT_TRUE(sameBits(y.step_size, x.step_size));
      EXPECT_TRUE(sameBits(y.X.R, x.X.R));
      EXPECT_TRUE(sameBits(y.X.t, x.X.t));
      EXPECT_TRUE(sameBits(y.robot_cost, x.robot_cost));
      for (int id = 0; id < kObjectiveCount; ++id) {
        EXPECT_TRUE(sameBits(y.objectives[id].cost, x.objectives[id].cost)) << kObjectiveNames[id];
        EXPECT_TRUE(sameBits(y.objectives[id].weighted, x.objectives[id].weighted));
        EXPECT_TRUE(sameBits(y.objectives[id].gradient, x.objectives[id].gradient));
      }
      if (!s.contributions) {
        // Solved as the commands solve (trace.bin's steps only): the same costs and gradients,
        // the contributions only replayed.
        EXPECT_TRUE(x.contributions.empty());
        ++n.steps;
        continue;
      }
      ASSERT_EQ(y.contributions.size(), x.contributions.size());
      for (size_t c = 0; c < x.contributions.size(); ++c) {
        EXPECT_EQ(y.contributions[c].point, x.contributions[c].point);
        EXPECT_EQ(y.contributions[c].kind, x.contributions[c].kind);
        EXPECT_TRUE(sameBits(y.contributions[c].vector, x.contributions[c].vector));
        n.robot_contributions += x.contributions[c].kind == ContributionKind::kRobot;
      }
      n.contributions += static_cast<int>(x.contributions.size());
      ++n.steps;
    }
  }
}

class TraceReplayBundled : public ::testing::TestWithParam<std::string> {};

TEST_P(TraceReplayBundled, EveryStepReplaysBitForBitFromUnder20KBPerAugmentation) {
  Counts n;
  for (const SolverKind solver : {SolverKind::kContact, SolverKind::kPaper}) {
    const Written w = augmentAndWrite(GetParam(), Method::kOptimize, solver, 2);
    expectBitIdentical(w.run, readAndReplay(w), n);
    // The budget, 20 KB per augmentation, is for the whole trace of the bundled mix
    // (trace.bin and trace.csv: 13.5 KB, docs/benchmarks.md); trace.bin alone must fit it for
    // every recording and either solver.
    EXPECT_LE(fs::file_size(w.dir / "trace.bin") / 2, 20u * 1024) << "trace.bin per augmentation";
    fs::remove_all(w.dir);
  }
  // As the commands run it: no contributions in memory during the solve.
  Counts without;
  const Written c = augmentAndWrite(GetParam(), Method::kOptimize, SolverKind::kContact, 2, false);
  expectBitIdentical(c.run, readAndReplay(c), without);
  EXPECT_GE(without.steps, 2 * 4);
  fs::remove_all(c.dir);
  const Written g = augmentAndWrite(GetParam(), Method::kGaussian, SolverKind::kContact, 2);
  Counts gaussian;
  expectBitIdentical(g.run, readAndReplay(g), gaussian);
  EXPECT_EQ(gaussian.steps, 2) << "the baseline records its check step only";
  fs::remove_all(g.dir);
  // Two augmentations per solver, each with target, descent, IK and check steps; IK gives two
  // robot contributions per state.
  EXPECT_GE(n.steps, 4 * 4);
  EXPECT_EQ(n.robot_contributions, 4 * 2 * static_cast<int>(g.run.layout.states));
  EXPECT_GT(n.contributions, n.robot_contributions);
}

INSTANTIATE_TEST_SUITE_P(Recordings, TraceReplayBundled,
                         ::testing::Values("draped_engine", "hanging_free", "on_platform",
                                           "snagged_pulley", "under_engine_pull"));

class TraceFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    w_ = augmentAndWrite("on_platform", Method::kOptimize, SolverKind::kContact, 2);
    std::ifstream in(w_.dir / "trace.bin", std::ios::binary);
    bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  void TearDown() override { fs::remove_all(w_.dir); }
  void write(const std::string& bytes) const {
    std::ofstream(w_.dir / "trace.bin", std::ios::binary | std::ios::trunc) << bytes;
  }
  Written w_;
  std::string bytes_;
};

TEST_F(TraceFileTest, EveryCutFileIsRefusedNamingIt) {
  ASSERT_GT(bytes_.size(), 200u);
  int refused = 0;
  for (size_t size = 0; size < bytes_.size(); size += 1 + size / 16) {
    try {
      decodeTraceFile(bytes_.substr(0, size), w_.dir / "trace.bin");
      ADD_FAILURE() << "read a trace cut to " << size << " bytes";
    } catch (const core::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("trace.bin: ", 0), 0u) << e.what();
      ++refused;
    }
  }
  EXPECT_GE(refused, 50);
  EXPECT_EQ(decodeTraceFile(bytes_, "trace.bin").size(), 2u);
}

TEST(TraceFile, ARunWithoutStepsReadsWithoutItsTraceFile) {
  Written w = augmentAndWrite("hanging_free", Method::kOptimize, SolverKind::kContact, 2);
  for (AugmentationResult& r : w.run.augmentations) r.trace.steps.clear();
  writeAugmentationOutputs(w.run, w.dir);
  fs::remove(w.dir / "trace.bin");
  const AugmentationRun back = loadAugmentations(w.dir / "augmentations.json");
  ASSERT_EQ(back.augmentations.size(), 2u);
  EXPECT_TRUE(back.augmentations[1].trace.steps.empty());
  EXPECT_LT(distance(back.augmentations[1].final, w.run.augmentations[1].final), 1e-12);
  fs::remove_all(w.dir);
}

TEST_F(TraceFileTest, AStepMovedAfterTheRunDoesNotReplay) {
  std::vector<TraceRecord> records = decodeTraceFile(bytes_, "trace.bin");
  TraceStep& last = records[1].trace.steps.back();
  last.X = perturbLeft(last.X, (Vector6d() << 0.01, 0, 0, 0, 0, 0).finished());
  write(encodeTraceFile(
      {{&records[0].target, &records[0].trace}, {&records[1].target, &records[1].trace}}));
  try {
    readAndReplay(w_);
    FAIL() << "replayed a moved step";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("augmentations.json: augmentation 1 does not replay: its "
                                         "target cost at the final transform is"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(TraceFileTest, ForeignHeadersAreRefused) {
  const std::uint32_t header_size = [&] {
    std::uint32_t h;
    std::memcpy(&h, bytes_.data() + 8, 4);
    return h;
  }();
  const std::string header = bytes_.substr(12, header_size);
  auto refusedWith = [&](std::string bytes, const std::string& message) {
    try {
      decodeTraceFile(bytes, "trace.bin");
      ADD_FAILURE() << "accepted: " << message;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  std::string wrong = bytes_;
  wrong[0] = 'X';
  refusedWith(wrong, "does not start with AUGTRACE");
  std::string other_version = header;
  other_version.replace(other_version.find("\"version\":1"), 11, "\"version\":7");
  refusedWith(bytes_.substr(0, 12) + other_version + bytes_.substr(12 + header_size),
              "is of another version than 1");
  std::string more_steps = header;
  const size_t at = more_steps.find("\"steps\":") + 8;
  more_steps.insert(at, "9");  // ten times the steps, or more
  std::string resized = bytes_.substr(0, 8);
  const auto size = static_cast<std::uint32_t>(more_steps.size());
  resized.append(reinterpret_cast<const char*>(&size), 4);
  refusedWith(resized + more_steps + bytes_.substr(12 + header_size), "columns");
  for (const std::string odd : {"{\"format\":1}", "[1,2]", "{\"format\":null}", "not json"}) {
    std::string bytes = "AUGTRACE";
    const auto n = static_cast<std::uint32_t>(odd.size());
    bytes.append(reinterpret_cast<const char*>(&n), 4);
    refusedWith(bytes + odd, "has no header of format augscope.trace");
  }
  std::string huge = bytes_;
  const std::uint32_t big = 1u << 30;
  std::memcpy(huge.data() + 8, &big, 4);
  refusedWith(huge, "declares a header of 1073741824 bytes");
}

}  // namespace
}  // namespace augment
