// Degenerate but legal input has defined behaviour:
// - all rope points identical, a rope partly outside the SDF grid, a transform range of zero:
//   every augmentation ends accepted or rejected with finite costs and transforms (zero range:
//   the identity, exactly);
// - zero-area and duplicate triangles: dropped by the loader, so the clean mesh's SDF;
// - a mesh that is not watertight: the SDF's sign by 3-ray parity vote (sdf.h), counted in
//   SdfBuildStats::open_meshes (the app warns; tests/cli/degenerate_cli_test.cpp);
// - coordinates far from the origin (10 km): the same augmentation as near it;
// - a single-state recording: an core::InputError naming the file.
#include <gtest/gtest.h>

#include <fstream>

#include "augment/example.h"
#include "augment/mesh.h"
#include "augment/sdf.h"
#include "augment/solver.h"
#include "common/run_command.h"
#include "common/synthetic_scene.h"
#include "core/input_error.h"

namespace {

namespace fs = std::filesystem;
using augment::AugmentationProblem;
using augment::AugmentationResult;
using augment::AugmentationStatus;
using augment::Example;
using augment::TriangleMesh;
using Eigen::Vector3d;

// Every number a result carries is finite, and it was decided.
void expectDecidedAndFinite(const AugmentationResult& r) {
  EXPECT_NE(r.status, AugmentationStatus::kNotRun);
  EXPECT_TRUE(r.final.tangent().allFinite()) << r.final.tangent().transpose();
  EXPECT_TRUE(r.target.tangent().allFinite());
  for (const auto& v : r.final_costs) {
    EXPECT_TRUE(std::isfinite(v.cost));
    EXPECT_TRUE(v.gradient.allFinite());
  }
  for (const auto& step : r.trace.steps) EXPECT_TRUE(step.X.tangent().allFinite());
  for (const augment::State& s : r.augmented.states) {
    for (const Vector3d& p : s.rope) EXPECT_TRUE(p.allFinite());
  }
}

std::vector<AugmentationResult> augmentSeeds(const augment::Scene& scene,
                                             const augment::SignedDistanceField& sdf,
                                             const Example& example, int count = 6) {
  const AugmentationProblem problem(scene, sdf, nullptr, example);
  std::vector<AugmentationResult> results;
  for (int seed = 0; seed < count; ++seed) {
    results.push_back(augment::optimizeAugmentation(problem, seed, /*trace=*/true));
  }
  return results;
}

TEST(DegenerateInput, AllRopePointsIdenticalIsDecidedAndFinite) {
  Example ex = testing_common::syntheticExample();
  for (augment::State& s : ex.states) {
    for (Vector3d& p : s.rope) p = Vector3d(0.3, 0.5, 0.5);
    s.grippers = {s.rope.front(), s.rope.back()};
  }
  ex.actions[0].grippers = ex.states[1].grippers;
  for (const AugmentationResult& r :
       augmentSeeds(testing_common::syntheticScene(), testing_common::syntheticSdf(), ex)) {
    expectDecidedAndFinite(r);
  }
}

TEST(DegenerateInput, RopePartlyOutsideTheSdfGridIsDecidedAndFinite) {
  // The synthetic grid ends at x = 0.8; this rope runs from x = 0.4 to 1.2.
  Example ex = testing_common::syntheticExample(0.2);
  for (augment::State& s : ex.states) {
    for (Vector3d& p : s.rope) p.x() += 0.8;
    s.grippers = {s.rope.front(), s.rope.back()};
  }
  ex.actions[0].grippers = ex.states[1].grippers;
  augment::Scene scene = testing_common::syntheticScene();
  scene.workspace.max.x() = 1.5;
  const auto sdf = testing_common::syntheticSdf();
  // Outside the grid the field reads as free space, farther the farther out.
  EXPECT_GT(sdf.value(Vector3d(1.2, 0.8, 0.5)), sdf.value(Vector3d(0.9, 0.8, 0.5)));
  for (const AugmentationResult& r : augmentSeeds(scene, sdf, ex)) expectDecidedAndFinite(r);
}

TEST(DegenerateInput, ZeroTransformRangeGivesTheIdentity) {
  augment::Scene scene = testing_common::syntheticScene();
  scene.transform_bounds.translation_min.setZero();
  scene.transform_bounds.translation_max.setZero();
  scene.transform_bounds.rotation_min.setZero();
  scene.transform_bounds.rotation_max.setZero();
  for (const AugmentationResult& r :
       augmentSeeds(scene, testing_common::syntheticSdf(), testing_common::syntheticExample(0.2))) {
    expectDecidedAndFinite(r);
    EXPECT_EQ(r.target.tangent(), augment::Vector6d::Zero());
    EXPECT_EQ(r.final.tangent(), augment::Vector6d::Zero());
  }
}

TEST(DegenerateInput, FarFromTheOriginGivesTheSameAugmentation) {
  // The synthetic task moved 10 km away (and 500 m up): the same transforms and costs.
  const Vector3d offset(1e4, -1e4, 500);
  augment::Scene far_scene = testing_common::syntheticScene();
  far_scene.workspace.min += offset;
  far_scene.workspace.max += offset;
  const auto far_sdf = testing_common::analyticSdf(
      Vector3d(-0.8, 0.0, -0.1) + offset, Vector3d(0.8, 1.6, 0.9) + offset, 0.01,
      [&](const Vector3d& p) { return testing_common::syntheticDistance(p - offset); });
  Example far = testing_common::syntheticExample(0.1);
  for (augment::State& s : far.states) {
    for (Vector3d& p : s.rope) p += offset;
    for (Vector3d& g : s.grippers) g += offset;
  }
  for (Vector3d& g : far.actions[0].grippers) g += offset;
  const auto near_results =
      augmentSeeds(testing_common::syntheticScene(), testing_common::syntheticSdf(),
                   testing_common::syntheticExample(0.1), 4);
  const auto far_results = augmentSeeds(far_scene, far_sdf, far, 4);
  for (size_t i = 0; i < near_results.size(); ++i) {
    SCOPED_TRACE(i);
    expectDecidedAndFinite(far_results[i]);
    EXPECT_EQ(far_results[i].status, near_results[i].status);
    // 1e-6: point coordinates of 1e4 m keep ~1e-12 m; the SDF's voxel lookup rounds differently
    // by far less than a voxel, and the solve amplifies that little over its ~150 steps.
    EXPECT_LT((far_results[i].final.tangent() - near_results[i].final.tangent()).norm(), 1e-6);
    for (int id = 0; id < augment::kObjectiveCount; ++id) {
      EXPECT_NEAR(far_results[i].final_costs[id].cost, near_results[i].final_costs[id].cost, 1e-6)
          << augment::kObjectiveNames[id];
    }
  }
}

// An axis-aligned box, outward-facing triangles.
TriangleMesh box(const Vector3d& lo, const Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  }
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

augment::SdfSettings gridAround(double half) {
  augment::SdfSettings s;
  s.resolution = 0.02;
  s.min = Vector3d::Constant(-half);
  s.max = Vector3d::Constant(half);
  return s;
}

TEST(DegenerateInput, ZeroAreaAndDuplicateTrianglesGiveTheCleanSdf) {
  const TriangleMesh clean = box(Vector3d::Constant(-0.2), Vector3d::Constant(0.2));
  TriangleMesh messy = clean;
  messy.triangles.push_back(clean.triangles[3]);  // a duplicate
  messy.triangles.push_back(clean.triangles[7]);  // another
  messy.triangles.emplace_back(0, 0, 1);          // zero area: a repeated vertex
  messy.vertices.emplace_back(0.0, 0.0, 0.0);     // zero area: three collinear vertices
  messy.triangles.emplace_back(0, static_cast<int>(messy.vertices.size()) - 1, 7);
  // Written and read back through the loader, as a user's file would be.
  const fs::path dir = testing_common::freshDir("degenerate_mesh");
  augment::saveObj(messy, dir / "messy.obj");
  const TriangleMesh loaded = augment::loadMesh(dir / "messy.obj");
  // The loader drops them (mesh.h), so the mesh is the clean, closed box again.
  EXPECT_EQ(loaded.triangles.size(), clean.triangles.size());
  EXPECT_TRUE(augment::checkWatertight(loaded).watertight());
  EXPECT_EQ(augment::checkWatertight(messy).nonmanifold_edges, 6) << "the test mesh has repeats";
  const auto s = gridAround(0.4);
  const augment::SignedDistanceField a = augment::buildSdf({&clean}, s);
  const augment::SignedDistanceField b = augment::buildSdf({&loaded}, s);
  ASSERT_EQ(a.values.size(), b.values.size());
  double worst = 0;
  for (size_t i = 0; i < a.values.size(); ++i) {
    worst = std::max(worst, static_cast<double>(std::abs(a.values[i] - b.values[i])));
  }
  EXPECT_LT(worst, 1e-6) << "degenerate triangles changed the field";
  fs::remove_all(dir);
}

TEST(DegenerateInput, SingleStateRecordingIsAnError) {
  const fs::path dir = testing_common::freshDir("single_state");
  nlohmann::json j = augment::exampleToJson(testing_common::syntheticExample());
  j["states"].erase(1);
  j["actions"] = nlohmann::json::array();
  std::ofstream(dir / "one_state.json") << j.dump();
  try {
    augment::loadExample(dir / "one_state.json");
    ADD_FAILURE() << "a single-state recording loaded";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("one_state.json: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("states"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
