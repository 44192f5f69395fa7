// ExactEnvironment: an independent geometric oracle for property tests. It answers distance and
// inside/outside questions about the environment by exact brute-force geometry over every
// triangle, with no FCL and no SDF grid (the product's two methods), so tests can check the
// product against something that does not share its failure modes.
//
// Terms (all in the world frame W, metres):
// - part: one named input mesh (e.g. a scene's environment mesh "pulley").
// - shell: a connected component of a part's triangles, two triangles being connected when they
//   share a vertex position (exactly equal coordinates, whatever the indices). The bundled meshes
//   are unions of closed, outward-wound shells that may overlap (assets/meshes/README.md).
// - unsignedDistance(p): min over all triangles of |p − closest point of the triangle| (Ericson,
//   Real-Time Collision Detection, 5.1.5). Exact up to rounding.
// - winding number w_S(p) of a shell S: the sum of the signed solid angles of its triangles seen
//   from p (Van Oosterom–Strackee) over 4π. For a closed outward shell it is 1 inside, 0 outside
//   (on the surface itself it is undefined: numerically 0 or 1 there, so inside() may answer
//   either way for points on a face). inside(p): w_S(p) >= 0.5 for some shell S. For an open
//   shell w is the generalized winding number (Jacobson et al. 2013).
// - signed distance of one shell s_S(p): −dist(p, ∂S) inside S, +dist(p, ∂S) outside.
// - signedDistance(p) = min over shells S of s_S(p). Outside every shell this is the unsigned
//   distance (exact). Inside, it is −(the largest over the shells containing p of the distance to
//   that shell's surface): the exact depth of p in the union when the shells containing p do not
//   overlap near p (precisely: when the nearest surface point of the deepest shell is not inside
//   another shell), and a lower bound on that depth otherwise (a shell lies inside the union, so
//   the nearest point outside the union is outside the shell too). As a minimum of 1-Lipschitz
//   functions it is 1-Lipschitz.
// - depth(p) = max(0, −signedDistance(p)): how far p is inside (0 outside).
// - tubeDepth(a, b, r): how far the capsule of radius r around the segment a–b reaches into the
//   environment (the usual capsule penetration, r − the least signed distance of its axis):
//   r − min over samples x of signedDistance(x), the samples spaced <= `spacing` along a–b, both
//   ends included. Positive: the capsule overlaps the environment; negative: its clearance.
//   Error: the true r − min over the whole segment is in [tubeDepth, tubeDepth + spacing/2], since
//   every segment point is within spacing/2 of a sample and signedDistance is 1-Lipschitz.
//
// Speed-ups that keep every answer exact (not approximate): each shell and each triangle keeps its
// axis-aligned bounding box. A triangle or shell whose box is no nearer than the best distance so
// far is skipped (the box distance is a lower bound of the triangle distance); a point outside a
// closed shell's box is outside the shell (w = 0) without summing; tubeDepth skips samples that the
// 1-Lipschitz bound shows cannot lower the minimum found so far. Shells that are not closed
// (checked on construction: every edge used by exactly two triangles in opposite directions) get
// no inside shortcut: their generalized winding number is always summed.
//
// Thread safety: a built ExactEnvironment is immutable; const methods may run concurrently.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "augment/mesh.h"

namespace augment {
struct Scene;
}

namespace testing_common {

// The point of triangle abc nearest to p (Ericson 5.1.5; degenerate triangles included).
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// The signed solid angle of triangle abc seen from p, in [−2π, 2π]: positive when p is on the side
// from which abc is clockwise (the inner side of an outward-wound surface); 0 when p is on the
// triangle's plane outside the triangle; ±2π (sign undefined) on the triangle itself.
double solidAngle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  const Eigen::Vector3d& c);

class ExactEnvironment {
 public:
  ExactEnvironment() = default;
  // Every environment mesh of the scene, its name as the part name.
  static ExactEnvironment fromScene(const augment::Scene& scene);

  // Adds a part (a world-frame mesh); returns its index. Empty meshes give a part with no shells.
  int addPart(const std::string& name, const augment::TriangleMesh& mesh_W);

  int partCount() const { return static_cast<int>(part_names_.size()); }
  const std::string& partName(int part) const { return part_names_.at(part); }
  int shellCount() const { return static_cast<int>(shells_.size()); }
  int shellPart(int shell) const { return shells_.at(shell).part; }
  bool shellClosed(int shell) const { return shells_.at(shell).closed; }
  int triangleCount() const;

  // `part` (optional) receives the part of the nearest triangle (−1 when there is none; then the
  // distance is +infinity).
  double unsignedDistance(const Eigen::Vector3d& p_W, int* part = nullptr) const;
  double windingNumber(const Eigen::Vector3d& p_W, int shell) const;
  bool inside(const Eigen::Vector3d& p_W) const;
  // `part`: inside, the part of the deepest shell containing p; outside, the nearest part.
  double signedDistance(const Eigen::Vector3d& p_W, int* part = nullptr) const;
  // 0 outside; inside, −signedDistance (`part`: the deepest shell's part, −1 outside).
  double depth(const Eigen::Vector3d& p_W, int* part = nullptr) const;
  // `part`: the part at the sample of least signed distance. Throws for spacing <= 0.
  double tubeDepth(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius,
                   double spacing = 2.5e-4, int* part = nullptr) const;

 private:
  struct Triangle {
    Eigen::Vector3d a, b, c;
    Eigen::Vector3d lo, hi;  // bounding box
  };
  struct Shell {
    int part = -1;
    bool closed = false;
    Eigen::Vector3d lo, hi;  // bounding box
    std::vector<Triangle> triangles;
  };
  // Squared distance from p to the shell's surface, pruned against `best2` (returns >= best2 when
  // nothing nearer than sqrt(best2) exists).
  double shellDistance2(const Shell& shell, const Eigen::Vector3d& p_W, double best2) const;
  bool insideShell(const Shell& shell, const Eigen::Vector3d& p_W) const;

  std::vector<std::string> part_names_;
  std::vector<Shell> shells_;
};

}  // namespace testing_common
