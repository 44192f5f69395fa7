// Triangle mesh I/O (assimp in, Wavefront OBJ out), closedness check and rigid transforms.
#include "augment/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unordered_map>

#include "augment/mesh_header_checks.h"
#include "core/input_error.h"

namespace augment {
namespace {

// Appends the triangles of every mesh below `node`, with the node transforms accumulated.
void collectNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                 TriangleMesh& out) {
  const aiMatrix4x4 X = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = X * mesh.mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      for (unsigned c = 0; c < 3; ++c) {
        if (face.mIndices[c] >= mesh.mNumVertices) {
          throw std::out_of_range("face " + std::to_string(f) + " uses vertex " +
                                  std::to_string(face.mIndices[c]) + " of " +
                                  std::to_string(mesh.mNumVertices));
        }
      }
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                 base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collectNode(scene, *node.mChildren[c], X, out);
}

// Drops triangles of exactly zero area (a repeated corner, or three collinear ones) and repeats of
// a triangle already kept (the same three corner positions, in any order or orientation). Neither
// bounds anything, and a repeat makes a closed mesh look open, whose parity-vote sign it then
// breaks (found by tests/augment/degenerate_input_test.cpp). Triangles with non-finite corners stay
// for the finiteness check.
void dropDegenerateAndRepeated(TriangleMesh& mesh) {
  std::map<std::array<double, 3>, int> first_at;  // exact position -> its first vertex index
  std::vector<int> position_id(mesh.vertices.size());
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    position_id[v] = first_at.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, v).first->second;
  }
  std::set<std::array<int, 3>> seen;
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]],
                          &c = mesh.vertices[t[2]];
    const double doubled_area = (b - a).cross(c - a).norm();
    if (doubled_area == 0) continue;
    std::array<int, 3> corners{position_id[t[0]], position_id[t[1]], position_id[t[2]]};
    std::sort(corners.begin(), corners.end());
    if (std::isfinite(doubled_area) && !seen.insert(corners).second) continue;
    kept.push_back(t);
  }
  mesh.triangles = std::move(kept);
}

// Drops vertices no triangle uses, keeping the order of the rest.
void compact(TriangleMesh& mesh) {
  std::vector<int> remap(mesh.vertices.size(), -1);
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(mesh.vertices.size());
  for (Eigen::Vector3i& t : mesh.triangles) {
    for (int c = 0; c < 3; ++c) {
      int& r = remap[t[c]];
      if (r < 0) {
        r = static_cast<int>(kept.size());
        kept.push_back(mesh.vertices[t[c]]);
      }
      t[c] = r;
    }
  }
  mesh.vertices = std::move(kept);
}

}  // namespace

TriangleMesh loadMesh(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw core::InputError(
        path, std::filesystem::exists(path, ec) ? "is not a regular file" : "mesh file not found");
  }
  checkMeshHeader(path);
  Assimp::Importer importer;
  // Keep lines and points out of the way; we only want surfaces.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (scene != nullptr) {
    // assimp 5.2's PLY reader can make faces of no vertices from a malformed face list, which its
    // validation passes and its triangulation then aborts on (an ai_assert: found by tests/fuzz,
    // regressions/mesh/ply_faces_without_vertices); so triangulation runs only after this check.
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
      for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f) {
        if (scene->mMeshes[m]->mFaces[f].mNumIndices == 0)
          throw core::InputError(path,
                                 "malformed mesh: face " + std::to_string(f) + " has no vertices");
      }
    }
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  }
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown error";
    throw core::InputError(path, "cannot parse mesh: " + why);
  }
  TriangleMesh mesh;
  try {
    collectNode(*scene, *scene->mRootNode, aiMatrix4x4(), mesh);
  } catch (const std::out_of_range& e) {
    throw core::InputError(path, std::string("malformed mesh: ") + e.what());
  }
  dropDegenerateAndRepeated(mesh);
  if (mesh.triangles.empty()) throw core::InputError(path, "mesh has no triangles");
  compact(mesh);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!mesh.vertices[v].allFinite()) {
      throw core::InputError(path, "vertex " + std::to_string(v) + " is not finite");
    }
  }
  return mesh;
}

const TriangleMesh& MeshReads::read(const std::filesystem::path& path) {
  auto file = meshes_.find(path);
  if (file == meshes_.end()) file = meshes_.emplace(path, loadMesh(path)).first;
  return file->second;
}

TriangleMesh MeshReads::scaled(const std::filesystem::path& path, const Eigen::Vector3d& scale) {
  TriangleMesh mesh = read(path);
  for (Eigen::Vector3d& v : mesh.vertices) v = v.cwiseProduct(scale);
  return mesh;
}

void saveObj(const TriangleMesh& mesh, const std::filesystem::path& path) {
  const std::filesystem::path tmp =
      path.string() + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr)
    throw core::InputError(path, std::string("cannot write: ") + std::strerror(errno));
  std::fprintf(f, "# %zu vertices, %zu triangles\n", mesh.vertices.size(), mesh.triangles.size());
  for (const Eigen::Vector3d& v : mesh.vertices) {
    std::fprintf(f, "v %.9g %.9g %.9g\n", v.x(), v.y(), v.z());
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    std::fprintf(f, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw core::InputError(path, "write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw core::InputError(path, "cannot rename temporary file: " + ec.message());
  }
}

WatertightReport checkWatertight(const TriangleMesh& mesh) {
  // Merge vertices with identical coordinates.
  std::map<std::array<double, 3>, int> ids;
  std::vector<int> id(mesh.vertices.size());
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    id[v] = ids.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(ids.size()))
                .first->second;
  }
  WatertightReport report;
  struct EdgeUse {
    int forward = 0;   // used as (low -> high)
    int backward = 0;  // used as (high -> low)
  };
  std::unordered_map<uint64_t, EdgeUse> edges;
  edges.reserve(mesh.triangles.size() * 2);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int a = id[t[0]], b = id[t[1]], c = id[t[2]];
    if (a == b || b == c || c == a) {
      ++report.degenerate_triangles;
      continue;  // collapsed: it has no proper edges
    }
    const Eigen::Vector3d& pa = mesh.vertices[t[0]];
    if ((mesh.vertices[t[1]] - pa).cross(mesh.vertices[t[2]] - pa).squaredNorm() == 0.0) {
      ++report.degenerate_triangles;
    }
    const int corners[3] = {a, b, c};
    for (int e = 0; e < 3; ++e) {
      const int u = corners[e], w = corners[(e + 1) % 3];
      const uint64_t key =
          (static_cast<uint64_t>(std::min(u, w)) << 32) | static_cast<uint32_t>(std::max(u, w));
      EdgeUse& use = edges[key];
      (u < w ? use.forward : use.backward)++;
    }
  }
  for (const auto& [key, use] : edges) {
    const int total = use.forward + use.backward;
    if (total == 1) {
      ++report.boundary_edges;
    } else if (total > 2) {
      ++report.nonmanifold_edges;
    } else if (use.forward != 1) {
      ++report.misoriented_edges;
    }
  }
  return report;
}

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WM) {
  TriangleMesh out;
  out.triangles = mesh.triangles;
  out.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& p_M : mesh.vertices) out.vertices.push_back(X_WM * p_M);
  return out;
}

Aabb bounds(const TriangleMesh& mesh) {
  Aabb box;
  for (const Eigen::Vector3d& p : mesh.vertices) box.extend(p);
  return box;
}

}  // namespace augment
