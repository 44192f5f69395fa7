// The scene generator (augment/scene_generator.h): over many seeds every part is a closed mesh
// inside the SDF grid and the platform, parts keep their gaps (checked on the meshes' vertices
// against the other parts' exact solids, not with the footprints the generator used), every
// scene has at least 6 scripts whose files load back to the same script, initial ropes are clear
// of the meshes by the scene's own SDF, and a seed decides everything. Also the mesh shapes'
// exact distances, and the bundled layout's numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "augment/engine_bay_layout.h"
#include "augment/generated_scripts.h"
#include "augment/mesh.h"
#include "augment/mesh_shapes.h"
#include "augment/recording_script.h"
#include "augment/scene.h"
#include "augment/scene_generator.h"
#include "augment/sdf.h"
#include "common/run_command.h"

namespace augment {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

constexpr int kSeeds = 20;  // seeds 0 .. kSeeds-1 for the per-scene properties

const GeneratedScene& scene(int seed) {
  static std::map<int, GeneratedScene> cache;
  auto it = cache.find(seed);
  if (it == cache.end()) it = cache.emplace(seed, generateScene(seed)).first;
  return it->second;
}

const BayPart* findPart(const GeneratedScene& g, const std::string& name) {
  for (const BayPart& p : g.parts) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

double partDistance(const BayPart& part, const Vector3d& p) {
  return bayDistance({part}, p);
}

TEST(MeshShapes, ExactDistancesOfABoxAndACylinder) {
  const BoxSolid box{{1, 2, 3}, {0.5, 0.25, 0.1}, rotationZ(M_PI / 2)};  // x half 0.5 along y
  EXPECT_NEAR(signedDistance(box, {1, 2, 3}), -0.1, 1e-12);
  EXPECT_NEAR(signedDistance(box, {1, 2.5 + 0.2, 3}), 0.2, 1e-12);  // beyond the +y face
  EXPECT_NEAR(signedDistance(box, {1 + 0.25 + 0.3, 2 + 0.5 + 0.4, 3}), 0.5, 1e-12);  // corner
  const CylinderSolid cylinder{{0, 0, 0}, {0, 0, 2}, 0.5};
  EXPECT_NEAR(signedDistance(cylinder, {0, 0, 1}), -0.5, 1e-12);
  EXPECT_NEAR(signedDistance(cylinder, {1.5, 0, 1}), 1.0, 1e-12);
  EXPECT_NEAR(signedDistance(cylinder, {0, 0, 2.3}), 0.3, 1e-12);
  EXPECT_NEAR(signedDistance(cylinder, {0.8, 0, -0.4}), 0.5, 1e-12);  // rim: (0.3, 0.4)
  // The meshes are closed and their vertices lie on the solids' surfaces.
  TriangleMesh mesh;
  addSolid(mesh, box);
  addSolid(mesh, cylinder);
  EXPECT_TRUE(checkWatertight(mesh).watertight());
  for (const Vector3d& v : mesh.vertices) {
    EXPECT_LT(std::min(std::abs(signedDistance(box, v)), std::abs(signedDistance(cylinder, v))),
              1e-12);
  }
}

TEST(EngineBayLayout, BundledLayoutKeepsEveryGap) {
  EXPECT_EQ(layoutProblem(bundledLayout()), "");
}

TEST(EngineBayLayout, FootprintGapOfSquares) {
  const Footprint a = boxFootprint({{0, 0}, 0, {1, 1}, 1});
  EXPECT_NEAR(footprintGap(a, boxFootprint({{3, 0}, 0, {0.5, 0.5}, 1})), 1.5, 1e-12);
  EXPECT_NEAR(footprintGap(a, boxFootprint({{3, 3}, 0, {1, 1}, 1})), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(footprintGap(a, boxFootprint({{1.5, 0}, M_PI / 4, {1, 1}, 1})), 0);  // overlapping
  // A square turned by 45 degrees: its corner is sqrt(2) from its centre.
  EXPECT_NEAR(footprintGap(a, boxFootprint({{4, 0}, M_PI / 4, {1, 1}, 1})), 3 - std::sqrt(2.0),
              1e-12);
}

TEST(SceneGenerator, LayoutsKeepTheirGapsOverManySeeds) {
  int checked = 0;
  for (int seed = 0; seed < 200; ++seed) {
    Rng rng(seed);
    EXPECT_EQ(layoutProblem(drawLayout(rng)), "") << "seed " << seed;
    ++checked;
  }
  EXPECT_EQ(checked, 200);
}

TEST(SceneGenerator, EveryMeshIsWatertight) {
  int meshes = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const GeneratedScene& g = scene(seed);
    ASSERT_GE(g.parts.size(), 6u) << "seed " << seed;
    for (const BayPart& part : g.parts) {
      const WatertightReport r = checkWatertight(part.mesh);
      EXPECT_TRUE(r.watertight()) << "seed " << seed << " " << part.name << ": boundary "
                                  << r.boundary_edges << ", nonmanifold " << r.nonmanifold_edges
                                  << ", misoriented " << r.misoriented_edges;
      EXPECT_EQ(r.degenerate_triangles, 0) << "seed " << seed << " " << part.name;
      ++meshes;
    }
  }
  EXPECT_GE(meshes, 6 * kSeeds);
}

TEST(SceneGenerator, PartsStayInsideTheSdfExtentAndOnThePlatform) {
  int parts = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const GeneratedScene& g = scene(seed);
    const nlohmann::ordered_json& sdf = g.scene.at("sdf");
    const Vector3d lo(sdf["min"][0], sdf["min"][1], sdf["min"][2]);
    const Vector3d hi(sdf["max"][0], sdf["max"][1], sdf["max"][2]);
    const Aabb platform = bounds(findPart(g, "platform")->mesh);
    EXPECT_EQ(platform.max.z(), 0.0) << "seed " << seed;  // the platform's top is z = 0
    for (const BayPart& part : g.parts) {
      const Aabb box = bounds(part.mesh);
      SCOPED_TRACE("seed " + std::to_string(seed) + " " + part.name);
      EXPECT_TRUE((box.min.array() >= lo.array()).all()) << box.min.transpose();
      EXPECT_TRUE((box.max.array() <= hi.array()).all()) << box.max.transpose();
      // Within the platform's footprint, and within the robot's reach in x (|x| <= 0.45) except
      // the parts spanning the platform.
      EXPECT_GE(box.min.y(), platform.min.y());
      EXPECT_LE(box.max.y(), platform.max.y());
      if (part.name != "platform" && part.name != "front" && part.name != "hood") {
        EXPECT_GE(box.min.x(), -0.47);
        EXPECT_LE(box.max.x(), 0.45);
        EXPECT_LE(box.max.z(), 0.5);              // low enough for the grippers to work above it
        EXPECT_NEAR(box.min.z(), -kSink, 1e-12);  // standing on the platform, not floating
      }
      ++parts;
    }
  }
  EXPECT_GE(parts, 6 * kSeeds);
}

TEST(SceneGenerator, PartsDoNotTouchEachOther) {
  // Every vertex of one part is outside the other parts' solids (the hood's posts and the
  // platform excepted: parts stand on the platform).
  const std::set<std::string> free_standing = {"front", "engine", "tank", "alternator", "pulley"};
  int pairs = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const GeneratedScene& g = scene(seed);
    for (const BayPart& a : g.parts) {
      for (const BayPart& b : g.parts) {
        if (&a == &b || !free_standing.count(a.name) || !free_standing.count(b.name)) continue;
        double closest = 1e9;
        for (const Vector3d& v : a.mesh.vertices) closest = std::min(closest, partDistance(b, v));
        EXPECT_GT(closest, 0.03) << "seed " << seed << ": " << a.name << " and " << b.name;
        ++pairs;
      }
    }
  }
  EXPECT_GE(pairs, 20 * kSeeds);
}

TEST(SceneGenerator, ScriptsLoadBackUnchanged) {
  const fs::path dir = testing_common::freshDir("generated_scripts");
  int loaded = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const GeneratedScene& g = scene(seed);
    EXPECT_GE(g.scripts.size(), 6u) << "seed " << seed;
    std::set<std::string> names;
    for (const RecordingScript& s : g.scripts) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " " + s.name);
      EXPECT_TRUE(names.insert(s.name).second);
      EXPECT_EQ(scriptProblem(s, g.parts), "");
      const fs::path file = dir / (std::to_string(seed) + "_" + s.name + ".json");
      std::ofstream(file) << jsonFileText(scriptJson(s, "../scene.json"));
      const RecordingScript back = loadRecordingScript(file);
      EXPECT_EQ(back.name, s.name);
      EXPECT_EQ(back.category, s.category);
      EXPECT_EQ(back.description, s.description);
      EXPECT_EQ(back.scene, dir / "../scene.json");
      ASSERT_EQ(back.via.size(), s.via.size());
      for (size_t i = 0; i < s.via.size(); ++i) EXPECT_EQ(back.via[i], s.via[i]);  // bit-exact
      ASSERT_EQ(back.waypoints.size(), s.waypoints.size());
      ASSERT_GE(back.waypoints.size(), 2u);
      for (size_t w = 0; w < s.waypoints.size(); ++w) {
        for (int k = 0; k < 2; ++k)
          EXPECT_EQ(back.waypoints[w].grippers[k], s.waypoints[w].grippers[k]);
      }
      ++loaded;
    }
  }
  EXPECT_GE(loaded, 6 * kSeeds);
  fs::remove_all(dir);
}

TEST(SceneGenerator, EveryCategoryAppearsAcrossSeeds) {
  std::map<std::string, int> seen;
  for (int seed = 0; seed < kSeeds; ++seed) {
    for (const RecordingScript& s : scene(seed).scripts) ++seen[s.name];
  }
  ASSERT_EQ(seen.size(), generatedScriptNames().size());
  for (const auto& [name, count] : seen) EXPECT_GE(count, kSeeds / 2) << name;
}

// Writes the scene's files (robot from the source tree) and loads them with loadScene.
fs::path writeScene(const GeneratedScene& g, const fs::path& dir) {
  fs::create_directories(dir / "meshes");
  for (const BayPart& p : g.parts) saveObj(p.mesh, dir / generatedMeshPath(p.name));
  nlohmann::ordered_json j = g.scene;
  j["robot"]["urdf"] = (testing_common::sourceDir() / "assets/robot/bimanual.urdf").string();
  j.erase("examples");
  std::ofstream(dir / "scene.json") << jsonFileText(j);
  return dir / "scene.json";
}

TEST(SceneGenerator, SceneFileLoadsAndInitialRopesAreClearOfItsSdf) {
  const fs::path dir = testing_common::freshDir("generated_scene");
  int ropes = 0;
  for (int seed : {0, 7}) {
    const GeneratedScene& g = scene(seed);
    const Scene s = loadScene(writeScene(g, dir / std::to_string(seed)));
    EXPECT_EQ(s.name, generatedSceneName(seed));
    ASSERT_EQ(s.environment.size(), g.parts.size());
    for (const EnvironmentMesh& m : s.environment) {
      EXPECT_TRUE(checkWatertight(m.mesh).watertight()) << m.name;  // also after the OBJ round trip
    }
    const SignedDistanceField sdf = sceneSdf(s, "");
    for (const RecordingScript& script : g.scripts) {
      const Points rope = ropeFromPolyline(script.via, s.rope.points, s.rope.length);
      double lowest = 1e9;
      for (const Vector3d& p : rope) lowest = std::min(lowest, sdf.value(p));
      // The grid's trilinear value is within about half a cell of the exact distance.
      EXPECT_GT(lowest, s.rope.radius - 0.006) << "seed " << seed << " " << script.name;
      ++ropes;
    }
  }
  EXPECT_GE(ropes, 12);
  fs::remove_all(dir);
}

TEST(SceneGenerator, SameSeedSameSceneOtherSeedOtherScene) {
  const GeneratedScene a = generateScene(11), b = generateScene(11), c = generateScene(12);
  EXPECT_EQ(jsonFileText(a.scene), jsonFileText(b.scene));
  EXPECT_EQ(jsonFileText(layoutJson(a.layout, 11)), jsonFileText(layoutJson(b.layout, 11)));
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (size_t i = 0; i < a.parts.size(); ++i) {
    EXPECT_EQ(a.parts[i].mesh.vertices, b.parts[i].mesh.vertices) << a.parts[i].name;
    EXPECT_EQ(a.parts[i].mesh.triangles, b.parts[i].mesh.triangles) << a.parts[i].name;
  }
  ASSERT_EQ(a.scripts.size(), b.scripts.size());
  for (size_t i = 0; i < a.scripts.size(); ++i) {
    EXPECT_EQ(jsonFileText(scriptJson(a.scripts[i], "s")),
              jsonFileText(scriptJson(b.scripts[i], "s")));
  }
  EXPECT_NE(jsonFileText(layoutJson(a.layout, 0)), jsonFileText(layoutJson(c.layout, 0)));
  // A redraw is another script of the same category, and itself reproducible.
  const auto r1 = generateScript(a.layout, a.parts, 11, "draped_engine", 1);
  const auto r2 = generateScript(a.layout, a.parts, 11, "draped_engine", 1);
  ASSERT_TRUE(r1 && r2);
  EXPECT_EQ(jsonFileText(scriptJson(*r1, "s")), jsonFileText(scriptJson(*r2, "s")));
  const auto own = std::find_if(a.scripts.begin(), a.scripts.end(),
                                [](const RecordingScript& s) { return s.name == "draped_engine"; });
  ASSERT_NE(own, a.scripts.end());
  EXPECT_NE(r1->via, own->via);
}

}  // namespace
}  // namespace augment
