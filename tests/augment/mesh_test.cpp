// Triangle meshes: the bundled engine-bay meshes are closed and outward, loadMesh rejects bad files
// with an core::InputError naming the file, saveObj round-trips, checkWatertight finds each kind of
// defect.
#include "augment/mesh.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <string>

#include "common/run_command.h"
#include "core/input_error.h"

namespace {

namespace fs = std::filesystem;
using augment::TriangleMesh;

using testing_common::sourceDir;

const char* const kBayParts[] = {"platform", "front",      "engine", "tank",
                                 "pulley",   "alternator", "hood"};

// Axis-aligned box [lo, hi], outward winding.
TriangleMesh box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) {
    m.vertices.emplace_back((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                            (k & 4) ? hi.z() : lo.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

// Signed volume of each connected component (triangles sharing a vertex index).
std::vector<double> shellVolumes(const TriangleMesh& m) {
  std::vector<int> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const Eigen::Vector3i& t : m.triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::vector<double> volume(m.vertices.size(), 0.0);
  std::vector<bool> used(m.vertices.size(), false);
  for (const Eigen::Vector3i& t : m.triangles) {
    const int root = find(t[0]);
    used[root] = true;
    volume[root] += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  }
  std::vector<double> out;
  for (size_t v = 0; v < volume.size(); ++v) {
    if (used[v]) out.push_back(volume[v]);
  }
  return out;
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("augscope_mesh_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // Expects loadMesh(path) to throw an core::InputError whose message starts with the file's name.
  void expectInputError(const fs::path& path, const std::string& what) {
    try {
      augment::loadMesh(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const core::InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(path.filename().string() + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(what), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    }
  }
  fs::path dir_;
};

TEST(BundledMeshes, EveryPartIsClosedOutwardAndSmall) {
  const fs::path dir = sourceDir() / "assets" / "meshes";
  size_t total = 0;
  for (const char* part : kBayParts) {
    SCOPED_TRACE(part);
    const TriangleMesh m = augment::loadMesh(dir / (std::string(part) + ".obj"));
    ASSERT_FALSE(m.triangles.empty());
    total += m.triangles.size();
    const augment::WatertightReport r = augment::checkWatertight(m);
    EXPECT_TRUE(r.watertight()) << "boundary " << r.boundary_edges << " nonmanifold "
                                << r.nonmanifold_edges << " misoriented " << r.misoriented_edges;
    EXPECT_EQ(r.degenerate_triangles, 0);
    // Outward orientation: every shell encloses a positive volume (>= 1 cm^3 for these parts).
    for (double v : shellVolumes(m)) EXPECT_GT(v, 1e-6);
  }
  EXPECT_LT(total, 5000u);
}

TEST(BundledMeshes, EveryObjInTheFolderIsWatertight) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(sourceDir() / "assets" / "meshes")) {
    if (entry.path().extension() != ".obj") continue;
    ++files;
    SCOPED_TRACE(entry.path().string());
    const TriangleMesh m = augment::loadMesh(entry.path());
    EXPECT_TRUE(augment::checkWatertight(m).watertight());
  }
  EXPECT_GE(files, 7);
}

TEST(BundledMeshes, LayoutMatchesTheSpecification) {
  const fs::path dir = sourceDir() / "assets" / "meshes";
  const augment::Aabb platform = augment::bounds(augment::loadMesh(dir / "platform.obj"));
  // Debian's assimp stores coordinates as float (ai_real): ~1e-7 relative.
  const double kFloat = 2e-7;
  EXPECT_NEAR((platform.min - Eigen::Vector3d(-0.5, 0.075, -0.28)).norm(), 0, kFloat);
  EXPECT_NEAR((platform.max - Eigen::Vector3d(0.5, 1.825, 0.0)).norm(), 0, kFloat);
  // Every other part stands on the platform (sunk 1 cm) and inside its footprint.
  for (const char* part : kBayParts) {
    if (std::string(part) == "platform") continue;
    SCOPED_TRACE(part);
    const augment::Aabb b = augment::bounds(augment::loadMesh(dir / (std::string(part) + ".obj")));
    EXPECT_NEAR(b.min.z(), -0.01, kFloat);
    EXPECT_GE(b.min.x(), -0.5 - kFloat);
    EXPECT_LE(b.max.x(), 0.5 + kFloat);
    EXPECT_GE(b.min.y(), 0.075);
    EXPECT_LE(b.max.y(), 1.825);
  }
  // The engine: top of the lift tabs at 0.40, the body centred at (0, 0.75).
  const augment::Aabb engine = augment::bounds(augment::loadMesh(dir / "engine.obj"));
  EXPECT_NEAR(engine.max.z(), 0.40, kFloat);
  EXPECT_NEAR(0.5 * (engine.min.y() + engine.max.y()), 0.75, kFloat);
}

TEST_F(TempDir, MissingFileNamesTheFile) {
  expectInputError(dir_ / "no_such_mesh.obj", "not found");
}

TEST_F(TempDir, GarbageFileNamesTheFile) {
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage.push_back(static_cast<char>((i * 7919 + 13) % 256));
  expectInputError(write("garbage.stl", garbage), "");
  expectInputError(write("garbage.obj", "this is not a mesh\n%%% 1 2 3\n"), "");
}

TEST_F(TempDir, EmptyObjNamesTheFile) {
  expectInputError(write("empty.obj", ""), "");
  expectInputError(write("comments.obj", "# nothing here\nv 0 0 0\nv 1 0 0\n"), "");
}

TEST_F(TempDir, NonFiniteVertexIsRejected) {
  expectInputError(write("inf.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n"), "not finite");
}

// A tetrahedron in OFF, with `header` in place of the "OFF" line and `counts` of the counts line.
std::string tetrahedronOff(const std::string& header, const std::string& counts) {
  return header + counts + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
}

TEST_F(TempDir, OffCountsBeyondTheFileAreRefusedBeforeAssimpAllocatesThem) {
  // Each of these once made assimp 5.2 allocate gigabytes for the declared faces.
  expectInputError(write("faces.off", tetrahedronOff("OFF\n", "4 3340530119 0\n")),
                   "OFF header declares 4 vertices and 3340530119 faces, more than its");
  expectInputError(write("vertices.off", tetrahedronOff("# a comment\nCOFF\n", "2000000000 4 0\n")),
                   "2000000000 vertices");
  // The counts wrap around in 32 bits as assimp reads them: 2^32 + 60 is 60.
  expectInputError(write("wrapped.off", tetrahedronOff("OFF ", "4 4294967356 0\n")),
                   "OFF header declares 4 vertices and 60 faces");
  expectInputError(write("dimension.off", tetrahedronOff("nOFF 3\n", "4 900 0\n")), "900 faces");
  // A header-less file is an OFF file by its extension, and its first number is the vertex count.
  expectInputError(write("headerless.off", tetrahedronOff("", "999 4 0\n")), "999 vertices");
}

// A tetrahedron in ASCII PLY, with `vertices` as the vertex count and `first_face` as the first
// face's line.
std::string tetrahedronPly(const std::string& vertices, const std::string& first_face) {
  return "ply\nformat ascii 1.0\nelement vertex " + vertices +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face 4\n"
         "property list uchar int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 1 0\n0 0 1\n" +
         first_face + "\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
}

TEST_F(TempDir, PlyCountsBeyondTheFileAreRefusedBeforeAssimpAllocatesThem) {
  expectInputError(write("list.ply", tetrahedronPly("4", "300000000 0 2 1")),
                   "PLY element 'face' 0 declares a list of 300000000 values, more than");
  expectInputError(write("vertices.ply", tetrahedronPly("4000000000", "3 0 2 1")),
                   "PLY element 'vertex' declares 4000000000 entries, more than the file's");
  // A length beyond its type (uchar) overran assimp's buffer.
  std::string long_list = tetrahedronPly("4", "300 0 2 1");
  for (int i = 0; i < 300; ++i) long_list += "0 ";
  expectInputError(write("long_list.ply", long_list),
                   "PLY element 'face' 0 declares a list of 300 values, more than its 1-byte");
  // A garbled header line: assimp reads on in its own way.
  std::string garbled = tetrahedronPly("4", "3 0 2 1");
  garbled.replace(garbled.find("property float y"), 16, "propertY float y");
  expectInputError(write("garbled.ply", garbled),
                   "PLY header line 5 ('propertY float y') is not a PLY header line");
  // Binary: the first face's length byte says 200 indices where the file holds 4 faces of 3.
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement face 4\n"
      "property list uchar int vertex_indices\nend_header\n";
  const float corners[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  binary.append(reinterpret_cast<const char*>(corners), sizeof corners);
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (int f = 0; f < 4; ++f) {
    binary.push_back(static_cast<char>(f == 0 ? 200 : 3));
    binary.append(reinterpret_cast<const char*>(faces[f]), sizeof faces[f]);
  }
  expectInputError(write("binary.ply", binary), "PLY element 'face' 0 declares a list of 200");
  binary[binary.size() - 4 * 13] = 3;
  const TriangleMesh m = augment::loadMesh(write("binary_ok.ply", binary));
  EXPECT_EQ(m.triangles.size(), 4u);
}

TEST_F(TempDir, PlyCountsWithinTheFileLoad) {
  const TriangleMesh m =
      augment::loadMesh(write("tetrahedron.ply", tetrahedronPly("4", "3 0 2 1")));
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 4u);
}

TEST_F(TempDir, OffCountsWithinTheFileLoad) {
  for (const std::string header : {"OFF\n", "# made by hand\nOFF\n", "OFF "}) {
    SCOPED_TRACE(header);
    const TriangleMesh m =
        augment::loadMesh(write("tetrahedron.off", tetrahedronOff(header, "4 4 0\n")));
    EXPECT_EQ(m.vertices.size(), 4u);
    EXPECT_EQ(m.triangles.size(), 4u);
  }
}
TEST_F(TempDir, SaveAndLoadRoundTrip) {
  TriangleMesh m = box({-0.1, 0.2, -0.3}, {0.123456789, 0.5, 0.7});
  m.vertices[7] += Eigen::Vector3d(3e-6, -2e-6, 0);  // not representable in %g with 6 digits
  const fs::path p = dir_ / "box.obj";
  augment::saveObj(m, p);
  const TriangleMesh back = augment::loadMesh(p);
  ASSERT_EQ(back.vertices.size(), m.vertices.size());
  ASSERT_EQ(back.triangles.size(), m.triangles.size());
  // assimp may reorder vertices; compare each triangle's corner coordinates. "%.9g" round-trips
  // floats exactly, and assimp reads into floats (ai_real): the error is float rounding.
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d& v = m.vertices[m.triangles[t][c]];
      EXPECT_LT((back.vertices[back.triangles[t][c]] - v).norm(), 1e-7 * v.norm()) << t;
      EXPECT_EQ(back.vertices[back.triangles[t][c]], v.cast<float>().cast<double>()) << t;
    }
  }
  EXPECT_TRUE(augment::checkWatertight(back).watertight());
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1) << "no temporary file left behind";
}

// A file is read once: a later read returns the first mesh even after the file changed; other
// files are read on their own.
TEST_F(TempDir, MeshReadsReadsEachFileOnce) {
  const fs::path a = dir_ / "a.obj", b = dir_ / "b.obj";
  augment::saveObj(box({0, 0, 0}, {1, 1, 1}), a);
  augment::saveObj(box({0, 0, 0}, {2, 2, 2}), b);
  augment::MeshReads reads;
  const TriangleMesh first = reads.read(a);
  EXPECT_EQ(first.vertices, augment::loadMesh(a).vertices);
  augment::saveObj(box({5, 5, 5}, {6, 6, 6}), a);
  EXPECT_EQ(reads.read(a).vertices, first.vertices);
  EXPECT_EQ(reads.read(b).vertices, augment::loadMesh(b).vertices);
  EXPECT_NE(reads.read(b).vertices, first.vertices);
  EXPECT_THROW(reads.read(dir_ / "missing.obj"), core::InputError);
  // Scaled per axis, from the same read: the file now on disk is not read again.
  const TriangleMesh scaled = reads.scaled(a, {2, 3, 0.5});
  ASSERT_EQ(scaled.vertices.size(), first.vertices.size());
  ASSERT_FALSE(scaled.vertices.empty());
  for (size_t i = 0; i < scaled.vertices.size(); ++i) {
    const Eigen::Vector3d& v = first.vertices[i];
    EXPECT_EQ(scaled.vertices[i], Eigen::Vector3d(2 * v.x(), 3 * v.y(), 0.5 * v.z()));
  }
  EXPECT_EQ(scaled.triangles, first.triangles);
}

TEST_F(TempDir, SaveIntoMissingFolderThrows) {
  EXPECT_THROW(augment::saveObj(box({0, 0, 0}, {1, 1, 1}), dir_ / "missing" / "box.obj"),
               core::InputError);
}

TEST(CheckWatertight, ClosedBox) {
  const augment::WatertightReport r = augment::checkWatertight(box({0, 0, 0}, {1, 2, 3}));
  EXPECT_TRUE(r.watertight());
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.degenerate_triangles, 0);
}

TEST(CheckWatertight, MissingTriangleLeavesThreeBoundaryEdges) {
  TriangleMesh m = box({0, 0, 0}, {1, 1, 1});
  m.triangles.pop_back();
  const augment::WatertightReport r = augment::checkWatertight(m);
  EXPECT_FALSE(r.watertight());
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_EQ(r.nonmanifold_edges, 0);
  EXPECT_EQ(r.misoriented_edges, 0);
}

TEST(CheckWatertight, FlippedTriangleMisorientsItsEdges) {
  TriangleMesh m = box({0, 0, 0}, {1, 1, 1});
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  const augment::WatertightReport r = augment::checkWatertight(m);
  EXPECT_EQ(r.misoriented_edges, 3);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_FALSE(r.watertight());
}

TEST(CheckWatertight, DuplicatedTriangleIsNonManifold) {
  TriangleMesh m = box({0, 0, 0}, {1, 1, 1});
  m.triangles.push_back(m.triangles[0]);
  const augment::WatertightReport r = augment::checkWatertight(m);
  EXPECT_EQ(r.nonmanifold_edges, 3);
  EXPECT_FALSE(r.watertight());
}

TEST(CheckWatertight, CoincidentVerticesAreMergedFirst) {
  // Every triangle gets its own three vertices (a "triangle soup"): still closed.
  const TriangleMesh m = box({0, 0, 0}, {1, 1, 1});
  TriangleMesh soup;
  for (const Eigen::Vector3i& t : m.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int c = 0; c < 3; ++c) soup.vertices.push_back(m.vertices[t[c]]);
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  EXPECT_TRUE(augment::checkWatertight(soup).watertight());
}

TEST(CheckWatertight, DegenerateTrianglesAreCounted) {
  TriangleMesh m = box({0, 0, 0}, {1, 1, 1});
  m.triangles.emplace_back(0, 0, 1);                            // repeated index
  m.vertices.push_back(0.5 * (m.vertices[0] + m.vertices[1]));  // collinear third corner
  m.triangles.emplace_back(0, 1, static_cast<int>(m.vertices.size()) - 1);
  const augment::WatertightReport r = augment::checkWatertight(m);
  EXPECT_EQ(r.degenerate_triangles, 2);
}

TEST(Transformed, MovesVerticesAndKeepsTriangles) {
  const TriangleMesh m = box({0, 0, 0}, {1, 2, 3});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  X.translation() = Eigen::Vector3d(10, 20, 30);
  const TriangleMesh w = augment::transformed(m, X);
  EXPECT_EQ(w.triangles, m.triangles);
  const augment::Aabb b = augment::bounds(w);
  // (x, y) -> (-y, x): x in [-2, 0], y in [0, 1].
  EXPECT_NEAR((b.min - Eigen::Vector3d(8, 20, 30)).norm(), 0, 1e-12);
  EXPECT_NEAR((b.max - Eigen::Vector3d(10, 21, 33)).norm(), 0, 1e-12);
  EXPECT_TRUE(augment::checkWatertight(w).watertight());
  EXPECT_GT(shellVolumes(w)[0], 0);
}

TEST(Bounds, EmptyMeshIsEmpty) {
  EXPECT_TRUE(augment::bounds(TriangleMesh{}).empty());
  EXPECT_FALSE(augment::bounds(box({0, 0, 0}, {1, 1, 1})).empty());
}

}  // namespace
