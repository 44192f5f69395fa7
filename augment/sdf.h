// SignedDistanceField: the environment's signed distance on a regular voxel grid, negative inside.
// Values are stored at voxel centres: centre (i,j,k) = origin + resolution * (i,j,k). Queries use
// trilinear interpolation, and the gradient is the exact gradient of that interpolant.
//
// The grid of SdfSettings{resolution h, min, max} has cells of size h tiling [min, max]; the values
// sit at the cell centres, so origin = min + h/2 and dims = round((max - min) / h). The
// interpolated region is the box spanned by the centres, [min + h/2, max - h/2] ("the centre box").
//
// Outside the centre box, value(p) = value(q) + |p - q| with q the point of the centre box nearest
// p (p clamped per axis), and the gradient is the gradient of that expression: the interpolant's
// gradient at q with the clamped axes' components zeroed, plus (p - q) / |p - q|. Value and
// gradient are continuous across the box's faces, and far points read as free space, farther the
// farther out.
//
// How values are built (buildSdf):
// 1. Inside/outside at every voxel centre by winding numbers counted along +z rays per grid column,
//    with a symbolic perturbation of the column so that rays through shared edges and vertices
//    count once. A voxel is inside when its winding number is >= 1, which makes overlapping or
//    touching shells a union.
// 2. Exact point-triangle distances for every voxel within 2h of a triangle (the narrow band).
// 3. Exact Euclidean distance transforms (Felzenszwalb-Huttenlocher) that also carry the nearest
//    seed voxel: outside voxels beyond the band take the distance to the closest triangle of their
//    nearest outside band voxel; inside voxels take the smallest distance to the closest surface
//    points of the nearest outside voxels of themselves and their six neighbours ("upper", an
//    upper bound of the depth).
// 4. Inside band voxels keep their exact distance when it is within h/2 of `upper`, or else when
//    its closest point is exposed (not inside or on another shell, by generalized winding
//    number). A triangle buried inside another shell (an overlap) is not on the union's surface
//    and must not produce near-zero values deep inside; such voxels take `upper`.
// A mesh that is not watertight (checkWatertight) cannot give winding numbers; then the sign is the
// majority vote of crossing parity along +x, +y and +z rays (SdfBuildStats::open_meshes counts
// such meshes). Known limits: an exterior gap narrower than a voxel is invisible to the
// voxelization (depths next to it are overestimated); a buried face within h/2 of the true depth
// can make a depth up to h/2 too shallow.
// The tests hold the error to sqrt(3)/2 h against brute force (measurements: docs/benchmarks.md).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "augment/mesh.h"
#include "augment/scene.h"
#include "core/input_error.h"

namespace augment {

// Lipschitz bounds of the interpolant including its extension outside the grid (see the file
// comment), globally and per block of `block`³ cells. Within one trilinear cell each gradient
// component is a bilinear blend of the cell's four edge differences along that axis over h, so
// |∇f|² ≤ Σ_a m_a² / h² with m_a the cell's largest edge difference along a
// (cellGradientBoundSquared); a region's bound is the largest over its cells (≈ 1 for an exact
// distance field away from medial surfaces). Outside the grid the clamped axes' components are
// replaced by a unit vector orthogonal to the rest, adding 1 under the root; only the blocks on
// the grid's faces hold the cells that points outside clamp to, so only they (and the global bound)
// carry it. Computed once per field (buildSdf and the cache loader fill
// SignedDistanceField::lipschitz); OccupancyObjective uses it to skip queries whose outcome cannot
// have changed.
struct SdfLipschitz {
  static constexpr int kBlockShift = 2;
  static constexpr int kBlock = 1 << kBlockShift;  // cells per block edge
  double global = 0;      // over the whole grid, with the outside term (≤ 2); 0: not computed
  double inv_global = 0;  // 1 / global (a multiply in the hot path instead of a division)
  Eigen::Vector3i blocks = Eigen::Vector3i::Zero();
  // Per block (x fastest): 1 / the largest bound of it and its neighbours.
  std::vector<double> inv_dilated;
};

struct SignedDistanceField {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // centre of voxel (0,0,0)
  double resolution = 0.01;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  // each >= 2 for a built field
  std::vector<float> values;  // x fastest: index = i + dims.x * (j + dims.y * k)
  SdfLipschitz lipschitz;     // of these values (lipschitzBounds)

  // Signed distance at p (metres); fills *gradient when non-null (the interpolant's gradient; its
  // norm is about 1 away from medial surfaces). Outside the centre box: see the file comment.
  // A non-finite p gives NaN. No allocation; safe to call concurrently.
  double value(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const;
  float at(int i, int j, int k) const { return values[i + dims.x() * (j + dims.y() * k)]; }
  Eigen::Vector3d centre(int i, int j, int k) const {
    return origin + resolution * Eigen::Vector3d(i, j, k);
  }
};

// The field's constants copied into locals for a loop of queries: SignedDistanceField::value
// reloads them from memory on every call (the compiler cannot prove the caller's stores do not
// alias them) and divides by the resolution each time. Same arithmetic, so the same results bit
// for bit. Valid while the field lives and its values are not resized.
//
// value() has a fast path for points strictly inside the centre box (nearly every query of the
// solver): no clamping, no outside term, one branch. It does the same operations in the same order
// as the general path (valueClamped), so both give the same bits there.
// `cell`, when given, receives the lower corner of the cell interpolated in (of the clamped point
// outside the box), as lipschitzRadius needs it.
struct SdfSampler {
  explicit SdfSampler(const SignedDistanceField& sdf);
  [[gnu::always_inline]] double value(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr,
                                      int* cell = nullptr) const;
  // The general path: any p, including outside the centre box and NaN.
  double valueClamped(const Eigen::Vector3d& p, Eigen::Vector3d* gradient, int* cell) const;
  // The trilinear interpolant in the cell with lower corner v at fraction t (x, then y, then z),
  // and when g is given its gradient in voxel units; both paths share it, so the same bits.
  [[gnu::always_inline]] double trilinear(const float* v, const double t[3], double* g) const;

  const float* values;
  double origin[3];
  double resolution, inv;
  int dims[3];
  double hi[3];  // dims − 1: the centre box is 0 < u < hi in voxel units
  int sy, sz;    // strides of y and z
};

struct SdfBuildStats {
  double seconds = 0;           // build or cache-load time
  bool from_cache = false;      // loaded from cache_file
  bool cache_rejected = false;  // a cache file existed but was corrupt, truncated or stale
  bool cache_written = false;   // a fresh build was written to cache_file
  int open_meshes = 0;          // meshes that are not watertight (sign by 3-ray parity vote)
  std::filesystem::path cache_file;
};

// The bounds of SdfLipschitz for the field's values.
SdfLipschitz lipschitzBounds(const SignedDistanceField& sdf);
// Σ_a m_a² / h² of cell (i, j, k) (corners i..i+1 etc.; see SdfLipschitz).
double cellGradientBoundSquared(const SignedDistanceField& sdf, int i, int j, int k);

// A radius r > 0 such that |SDF(q) − SDF(p)| < reach for every q with |q − p| < r, up to rounding
// (callers keep a slack in reach; OccupancyObjective's is 1e-9 m): reach over the bound of the
// blocks around p's cell, at most one block, or reach / global when that is larger. Needs
// bounds.global > 0. Why it is safe: a segment from p shorter than one block stays, after clamping
// to the grid (1-Lipschitz per axis), within the blocks next to the block of p's clamped cell,
// where every cell's gradient (with the outside term) is at most the dilated bound.
// lipschitzRadiusAtCell takes p's cell from SdfSampler::value instead of p.
inline double lipschitzRadiusAtCell(const SdfSampler& sdf, const SdfLipschitz& bounds,
                                    const int cell[3], double reach) {
  const double r_global = reach * bounds.inv_global;
  if (bounds.inv_dilated.empty()) return r_global;
  constexpr int shift = SdfLipschitz::kBlockShift;
  const size_t index =
      (cell[0] >> shift) +
      static_cast<size_t>(bounds.blocks.x()) *
          ((cell[1] >> shift) + static_cast<size_t>(bounds.blocks.y()) * (cell[2] >> shift));
  const double r_local =
      std::min(reach * bounds.inv_dilated[index], SdfLipschitz::kBlock * sdf.resolution);
  return std::max(r_global, r_local);
}

inline double lipschitzRadius(const SdfSampler& sdf, const SdfLipschitz& bounds,
                              const Eigen::Vector3d& p, double reach) {
  int cell[3];
  sdf.value(p, nullptr, cell);
  return lipschitzRadiusAtCell(sdf, bounds, cell, reach);
}

// Builds the SDF of the union of the meshes (world frame) over the settings' extent.
// Throws core::InputError for a non-positive resolution or an extent narrower than two voxels.
SignedDistanceField buildSdf(const std::vector<const TriangleMesh*>& meshes,
                             const SdfSettings& settings, SdfBuildStats* stats = nullptr);

// 64-bit FNV-1a hash of the meshes' vertex and triangle data, the settings and the SDF algorithm
// version; the cache key.
uint64_t sdfKey(const std::vector<const TriangleMesh*>& meshes, const SdfSettings& settings);

// Loads the SDF of the scene's environment meshes from cache_dir/sdf-<key>.bin, or builds it and
// writes that file (temporary file + rename). A corrupt, truncated or mismatching cache file is
// ignored and rebuilt. An empty cache_dir disables caching. Failing to write the cache is not an
// error (stats->cache_written stays false).
SignedDistanceField sceneSdf(const Scene& scene, const std::filesystem::path& cache_dir,
                             SdfBuildStats* stats = nullptr);

// Same, for explicit meshes and settings.
SignedDistanceField cachedSdf(const std::vector<const TriangleMesh*>& meshes,
                              const SdfSettings& settings, const std::filesystem::path& cache_dir,
                              SdfBuildStats* stats = nullptr);

// Default cache folder: $AUGSCOPE_CACHE, else $XDG_CACHE_HOME/augscope, else ~/.cache/augscope.
std::filesystem::path defaultSdfCacheDir();

// Closest point to p on the triangle (a, b, c) and the squared distance to it, exact up to
// rounding; also for degenerate triangles.
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);
double pointTriangleDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c);

inline SdfSampler::SdfSampler(const SignedDistanceField& sdf)
    : values(sdf.values.data()),
      origin{sdf.origin.x(), sdf.origin.y(), sdf.origin.z()},
      resolution(sdf.resolution),
      inv(1.0 / sdf.resolution),
      dims{sdf.dims.x(), sdf.dims.y(), sdf.dims.z()},
      hi{sdf.dims.x() - 1.0, sdf.dims.y() - 1.0, sdf.dims.z() - 1.0},
      sy(sdf.dims.x()),
      sz(sdf.dims.x() * sdf.dims.y()) {
  AUGSCOPE_CHECK(!sdf.values.empty(), "sampling an empty SignedDistanceField");
}

inline double SdfSampler::value(const Eigen::Vector3d& p, Eigen::Vector3d* gradient,
                                int* cell) const {
  const double ux = (p.x() - origin[0]) * inv;
  const double uy = (p.y() - origin[1]) * inv;
  const double uz = (p.z() - origin[2]) * inv;
  // False for NaN too, which takes the general path.
  if (!(ux > 0 && ux < hi[0] && uy > 0 && uy < hi[1] && uz > 0 && uz < hi[2]))
    return valueClamped(p, gradient, cell);
  // 0 < u < dims − 1, so the cell index is at most dims − 2 without clamping.
  const int ix = static_cast<int>(ux), iy = static_cast<int>(uy), iz = static_cast<int>(uz);
  if (cell != nullptr) {
    cell[0] = ix;
    cell[1] = iy;
    cell[2] = iz;
  }
  const double t[3] = {ux - ix, uy - iy, uz - iz};
  double g[3];
  // "+ 0.0": the general path adds its zero outside term, which turns −0 into +0.
  const double d =
      trilinear(values + ix + sy * iy + sz * iz, t, gradient != nullptr ? g : nullptr) + 0.0;
  if (gradient != nullptr) *gradient = Eigen::Vector3d(g[0] * inv, g[1] * inv, g[2] * inv);
  return d;
}

inline double SdfSampler::trilinear(const float* v, const double t[3], double* g) const {
  const double v000 = v[0], v100 = v[1], v010 = v[sy], v110 = v[1 + sy];
  const double v001 = v[sz], v101 = v[1 + sz], v011 = v[sy + sz], v111 = v[1 + sy + sz];
  const double tx = t[0], ty = t[1], tz = t[2];
  const double c00 = v000 + tx * (v100 - v000), c10 = v010 + tx * (v110 - v010);
  const double c01 = v001 + tx * (v101 - v001), c11 = v011 + tx * (v111 - v011);
  const double c0 = c00 + ty * (c10 - c00), c1 = c01 + ty * (c11 - c01);
  if (g != nullptr) {
    const double dx0 = (1 - ty) * (v100 - v000) + ty * (v110 - v010);
    const double dx1 = (1 - ty) * (v101 - v001) + ty * (v111 - v011);
    g[0] = (1 - tz) * dx0 + tz * dx1;
    g[1] = (1 - tz) * (c10 - c00) + tz * (c11 - c01);
    g[2] = c1 - c0;
  }
  return c0 + tz * (c1 - c0);
}

inline double SdfSampler::valueClamped(const Eigen::Vector3d& p, Eigen::Vector3d* gradient,
                                       int* cell) const {
  double t[3];     // fractional position in the cell
  int i0[3];       // lower corner of the cell
  double off[3];   // p - clamp(p), metres
  bool inside[3];  // p within the centre box along this axis
  double off2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - origin[a]) * inv;
    const double top = dims[a] - 1;
    const double c = u > 0 ? (u < top ? u : top) : 0;  // NaN clamps to 0; off below stays NaN
    int i = static_cast<int>(c);
    if (i > dims[a] - 2) i = dims[a] - 2;
    i0[a] = i;
    t[a] = c - i;
    off[a] = (u - c) * resolution;
    inside[a] = u == c;
    off2 += off[a] * off[a];
  }
  if (cell != nullptr) std::copy(i0, i0 + 3, cell);
  double g[3];
  // 0 inside the centre box (the common case: no square root), NaN for a NaN p.
  const double out = off2 == 0 ? 0.0 : std::sqrt(off2);
  const double d =
      trilinear(values + i0[0] + sy * i0[1] + sz * i0[2], t, gradient != nullptr ? g : nullptr) +
      out;
  if (gradient != nullptr) {
    Eigen::Vector3d grad(inside[0] ? g[0] * inv : 0.0, inside[1] ? g[1] * inv : 0.0,
                         inside[2] ? g[2] * inv : 0.0);
    if (out > 0) grad += Eigen::Vector3d(off[0], off[1], off[2]) / out;
    *gradient = grad;
  }
  return d;
}

inline double SignedDistanceField::value(const Eigen::Vector3d& p,
                                         Eigen::Vector3d* gradient) const {
  return SdfSampler(*this).value(p, gradient);
}

}  // namespace augment
