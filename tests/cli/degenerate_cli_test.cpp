// Degenerate input through the command line: a scene mesh that is not watertight gives a warning
// naming it and the fallback (the run goes on); a transform range of zero loads and gives identity
// transforms; a single-state recording is one error line, exit 2, and no output.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "augment/augmentation_io.h"
#include "augment/mesh.h"
#include "common/run_command.h"
#include "common/scene_copy.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

TEST(DegenerateCli, OpenMeshWarnsAndTheRunGoesOn) {
  const fs::path dir = testing_common::freshDir("open_mesh");
  augment::TriangleMesh platform = augment::loadMesh(sourceDir() / "assets/meshes/platform.obj");
  platform.triangles.pop_back();  // a hole
  augment::saveObj(platform, dir / "open_platform.obj");
  const fs::path scene = testing_common::writeSceneCopy(dir, [&](nlohmann::json& s) {
    s["environment"][0]["mesh"] = (dir / "open_platform.obj").string();
  });
  const auto r = runAugscope({"augment", testing_common::examplePath("on_platform").string(),
                              "--scene", scene.string(), "-n", "2", "--cache",
                              (dir / "cache").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("augscope: warning: engine_bay.json: mesh 'platform' (open_platform.obj) "
                       "is not watertight (3 boundary, 0 non-manifold, 0 misoriented edges); its "
                       "SDF sign comes from a 3-ray parity vote"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(dir / "out/augmentations.json"));
  fs::remove_all(dir);
}

TEST(DegenerateCli, ZeroTransformRangeGivesIdentityTransforms) {
  const fs::path dir = testing_common::freshDir("zero_range");
  const fs::path scene = testing_common::writeSceneCopy(dir, [](nlohmann::json& s) {
    for (const char* key : {"translation_min", "translation_max", "rotation_min", "rotation_max"})
      s["transform_bounds"][key] = {0, 0, 0};
  });
  const auto r =
      runAugscope({"augment", testing_common::examplePath("draped_engine").string(), "--scene",
                   scene.string(), "-n", "3", "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto run = augment::loadAugmentations(dir / "out/augmentations.json");
  ASSERT_EQ(run.augmentations.size(), 3u);
  for (const auto& a : run.augmentations) {
    EXPECT_EQ(a.final.tangent(), augment::Vector6d::Zero());
    // The identity keeps the recording where it is: accepted unless IK cannot reproduce it.
    EXPECT_NE(a.status, augment::AugmentationStatus::kNotRun);
  }
  fs::remove_all(dir);
}

TEST(DegenerateCli, SingleStateRecordingIsOneErrorLine) {
  const fs::path dir = testing_common::freshDir("single_state_cli");
  nlohmann::json j = nlohmann::json::parse(slurp(testing_common::examplePath("draped_engine")));
  j["states"] = nlohmann::json::array({j["states"][0]});
  j["actions"] = nlohmann::json::array();
  j["scene"] = (sourceDir() / "scenes/engine_bay.json").string();
  std::ofstream(dir / "one_state.json") << j.dump();
  const auto r =
      runAugscope({"augment", (dir / "one_state.json").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("augscope: error: one_state.json: "), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

}  // namespace
