// TriangleMesh: an indexed triangle mesh in metres. Environment meshes are stored already moved
// into the world frame (their scene pose applied), so every consumer (SDF, renderer, FCL) sees one
// frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace augment {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside
};

// Closedness of a mesh: every undirected edge must be shared by exactly two triangles with opposite
// orientation. Counts are of edges after merging vertices that coincide exactly.
struct WatertightReport {
  int boundary_edges = 0;     // edges used by one triangle
  int nonmanifold_edges = 0;  // edges used by more than two triangles
  int misoriented_edges = 0;  // edges used twice in the same direction
  int degenerate_triangles = 0;
  bool watertight() const {
    return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0;
  }
};

// Loads any format assimp reads (OBJ/STL/PLY/DAE...), all sub-meshes merged, identical vertices
// joined, triangles of exactly zero area and repeated triangles (same corners) dropped. Throws
// core::InputError naming the file for unreadable or empty meshes and non-finite vertices.
// Not cheap even for a small file: assimp 5.2 zeroes a 32 MB stream buffer per OBJ read
// (docs/benchmarks.md), so read a file once (MeshReads).
TriangleMesh loadMesh(const std::filesystem::path& path);

// loadMesh once per file: the robot's two arms share their link meshes.
class MeshReads {
 public:
  const TriangleMesh& read(const std::filesystem::path& path);
  // The file's mesh with every vertex scaled per axis (a URDF <mesh scale>).
  TriangleMesh scaled(const std::filesystem::path& path, const Eigen::Vector3d& scale);

 private:
  std::map<std::filesystem::path, TriangleMesh> meshes_;
};

// Writes a Wavefront OBJ (used by the asset generator); goes through a temporary file and rename.
void saveObj(const TriangleMesh& mesh, const std::filesystem::path& path);

WatertightReport checkWatertight(const TriangleMesh& mesh);
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WM);

struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool empty() const { return (max.array() < min.array()).any(); }
};
Aabb bounds(const TriangleMesh& mesh);

}  // namespace augment
