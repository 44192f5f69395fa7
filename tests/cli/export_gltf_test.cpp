// `augscope export-gltf`: the file read back through assimp's glTF importer holds the scene's
// meshes exactly (vertex and triangle counts, bounding boxes in augscope's world after the y-up
// root is undone), a rope tube at the rope's radius around the recorded rope points (exact
// distances), and with --all-steps exactly one rope visible at every step.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Importer.hpp>

#include <functional>
#include <nlohmann/json.hpp>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "augment/scene.h"
#include "common/expect_refused.h"
#include "common/run_command.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;

struct Imported {
  std::unique_ptr<Assimp::Importer> importer = std::make_unique<Assimp::Importer>();
  const aiScene* scene = nullptr;
  // Node name -> its meshes' vertices in augscope's world frame (root's y-up map undone).
  std::map<std::string, std::vector<Eigen::Vector3d>> vertices;
  std::map<std::string, int> triangles;
};

Imported import(const fs::path& file) {
  Imported r;
  r.scene = r.importer->ReadFile(file.string(), aiProcess_ValidateDataStructure);
  if (!r.scene) {
    ADD_FAILURE() << r.importer->GetErrorString();
    return r;
  }
  aiMatrix4x4 root_inverse = r.scene->mRootNode->mTransformation;
  root_inverse.Inverse();
  std::function<void(const aiNode*, const aiMatrix4x4&)> walk = [&](const aiNode* node,
                                                                    const aiMatrix4x4& parent) {
    const aiMatrix4x4 global = parent * node->mTransformation;
    const aiMatrix4x4 world = root_inverse * global;
    std::string name = node->mName.C_Str();
    if (name.size() > 5 && name.compare(name.size() - 5, 5, "/pose") == 0)
      name = name.substr(0, name.size() - 5);  // meshes sit under LAYER/pose
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      const aiMesh* mesh = r.scene->mMeshes[node->mMeshes[m]];
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D p = world * mesh->mVertices[v];
        r.vertices[name].push_back({p.x, p.y, p.z});
      }
      for (unsigned f = 0; f < mesh->mNumFaces; ++f)
        r.triangles[name] += mesh->mFaces[f].mNumIndices == 3;
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], global);
  };
  walk(r.scene->mRootNode, aiMatrix4x4());
  return r;
}

class ExportGltf : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing_common::freshDir("export_gltf");
    const auto r = runAugscope(
        {"augment", (testing_common::sourceDir() / "assets/examples/draped_engine.json").string(),
         "-n", "2", "--seed", "0", "--cache", testing_common::testCacheDir(), "--out",
         (dir_ / "run").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path ExportGltf::dir_;

TEST_F(ExportGltf, AStepHoldsTheSceneMeshesExactlyAndTheRopeTubeAtItsRadius) {
  const fs::path out = dir_ / "step0.glb";
  const auto r = runAugscope({"export-gltf", (dir_ / "run").string(), "--aug", "0", "--step", "0",
                              "--cache", testing_common::testCacheDir(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Imported glb = import(out);
  ASSERT_TRUE(glb.scene);
  const augment::Scene scene =
      augment::loadScene(testing_common::sourceDir() / "scenes/engine_bay.json");
  ASSERT_EQ(scene.environment.size(), 7u);
  for (const augment::EnvironmentMesh& m : scene.environment) {
    const auto& v = glb.vertices.at("environment/" + m.name);
    ASSERT_EQ(v.size(), m.mesh.vertices.size()) << m.name;
    EXPECT_EQ(glb.triangles.at("environment/" + m.name), int(m.mesh.triangles.size())) << m.name;
    Eigen::Vector3d lo = v[0], hi = v[0], want_lo = m.mesh.vertices[0],
                    want_hi = m.mesh.vertices[0];
    for (size_t i = 0; i < v.size(); ++i) {
      lo = lo.cwiseMin(v[i]);
      hi = hi.cwiseMax(v[i]);
      want_lo = want_lo.cwiseMin(m.mesh.vertices[i]);
      want_hi = want_hi.cwiseMax(m.mesh.vertices[i]);
    }
    EXPECT_LT((lo - want_lo).cwiseAbs().maxCoeff(), 1e-5) << m.name;
    EXPECT_LT((hi - want_hi).cwiseAbs().maxCoeff(), 1e-5) << m.name;
  }
  // The tube is rings (and end spheres) of 1 cm around the rope points of every state, moved by
  // step 0's transform (read from trace.bin), so each vertex is 1 cm from one of them.
  augment::Example original =
      augment::loadExample(testing_common::sourceDir() / "assets/examples/draped_engine.json");
  const augment::AugmentationRun run = augment::loadAugmentations(dir_ / "run/augmentations.json");
  const augment::RigidTransform& X = run.augmentations.at(0).trace.steps.at(0).X;
  for (augment::State& s : original.states)
    for (Eigen::Vector3d& p : s.rope) p = X.apply(p, run.centroid);
  const auto& tube = glb.vertices.at("rope");
  ASSERT_GT(tube.size(), 1000u);
  for (const Eigen::Vector3d& v : tube) {
    double off = 1e9;
    for (const augment::State& s : original.states)
      for (const Eigen::Vector3d& p : s.rope) off = std::min(off, std::abs((v - p).norm() - 0.01));
    ASSERT_LT(off, 1e-4) << v.transpose();
  }
  EXPECT_GT(glb.triangles.at("robot/left_link_1"), 0);
}

TEST_F(ExportGltf, AllStepsShowExactlyOneRopePerStepAndTheFileIsReproducible) {
  const fs::path out = dir_ / "all.glb", again = dir_ / "again.glb";
  for (const fs::path& f : {out, again}) {
    const auto r = runAugscope({"export-gltf", (dir_ / "run").string(), "--aug", "0", "--all-steps",
                                "--seconds-per-step", "0.1", "--cache",
                                testing_common::testCacheDir(), "--out", f.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(testing_common::slurp(out), testing_common::slurp(again));
  const Imported glb = import(out);
  ASSERT_TRUE(glb.scene);
  ASSERT_EQ(glb.scene->mNumAnimations, 1u);
  const aiAnimation& anim = *glb.scene->mAnimations[0];
  const double ticks = anim.mTicksPerSecond > 0 ? anim.mTicksPerSecond : 1.0;
  const int steps = int(std::lround(anim.mDuration / ticks / 0.1));
  ASSERT_GE(steps, 10);
  // Scale of a channel at time t (seconds), by linear interpolation of its keys.
  auto scaleAt = [&](const aiNodeAnim& c, double t) {
    const double tick = t * ticks;
    for (unsigned k = 0; k + 1 < c.mNumScalingKeys; ++k) {
      const aiVectorKey &a = c.mScalingKeys[k], &b = c.mScalingKeys[k + 1];
      if (tick >= a.mTime && tick <= b.mTime)
        return a.mValue.x +
               (b.mValue.x - a.mValue.x) * (tick - a.mTime) / std::max(b.mTime - a.mTime, 1e-9);
    }
    return double(c.mScalingKeys[c.mNumScalingKeys - 1].mValue.x);
  };
  std::map<std::string, const aiNodeAnim*> channel_of;
  for (unsigned c = 0; c < anim.mNumChannels; ++c)
    channel_of[anim.mChannels[c]->mNodeName.C_Str()] = anim.mChannels[c];
  int ropes = 0;
  for (const auto& [name, v] : glb.vertices) ropes += name.rfind("rope@", 0) == 0;
  ASSERT_GT(ropes, 1);
  for (int s = 0; s < steps; ++s) {
    int visible = 0;
    for (const auto& [name, v] : glb.vertices) {
      if (name.rfind("rope@", 0) != 0) continue;
      const auto it = channel_of.find(name);
      const double scale = it == channel_of.end() ? 1.0 : scaleAt(*it->second, (s + 0.5) * 0.1);
      EXPECT_TRUE(scale == 0.0 || scale == 1.0) << name << " at step " << s;
      visible += scale == 1.0;
    }
    EXPECT_EQ(visible, 1) << "step " << s;
  }
}

TEST_F(ExportGltf, BadInputIsOneLineExitTwoAndNoOutput) {
  const std::string run = (dir_ / "run").string();
  testing_common::expectRefused({"export-gltf", run, "--out", (dir_ / "x.png").string()},
                                "must be a .glb file", dir_ / "x.png");
  testing_common::expectRefused(
      {"export-gltf", run, "--step", "3", "--all-steps", "--out", (dir_ / "y.glb").string()},
      "--step and --all-steps exclude each other", dir_ / "y.glb");
  testing_common::expectRefused(
      {"export-gltf", run, "--aug", "7", "--out", (dir_ / "z.glb").string()}, "augmentation",
      dir_ / "z.glb");
}

}  // namespace
