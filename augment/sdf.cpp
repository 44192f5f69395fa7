// Signed distance field construction (winding-number voxelization, exact EDT, exact narrow band)
// and its on-disk cache. The method is described in sdf.h.
#include "augment/sdf.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <system_error>

#include "core/input_error.h"

namespace augment {
namespace {

// Bump when the construction changes, so that old cache files are not reused.
constexpr uint32_t kSdfAlgorithmVersion = 2;  // its history: docs/formats.md (SDF cache)
constexpr uint32_t kCacheFormatVersion = 1;
constexpr char kCacheMagic[8] = {'A', 'U', 'G', 'S', 'D', 'F', '\0', '\n'};
constexpr double kBandVoxels = 2.0;  // exact distances within this many voxels of a triangle
constexpr double kFar = 1e20;        // "no seed" in the distance transform
// An inside voxel keeps its exact narrow-band distance unless it is shallower than the distance to
// a known surface point by more than this many voxels (then it came from a buried triangle).
constexpr double kTrustVoxels = 0.5;

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Grid {
  Eigen::Vector3d origin;
  double h;
  Eigen::Vector3i dims;
  int64_t count() const { return int64_t(dims[0]) * dims[1] * dims[2]; }
  int64_t index(int i, int j, int k) const {
    return i + int64_t(dims[0]) * (j + int64_t(dims[1]) * k);
  }
};

Grid makeGrid(const SdfSettings& s) {
  if (!(s.resolution > 0) || !std::isfinite(s.resolution)) {
    throw core::InputError("sdf.resolution must be positive, got " + std::to_string(s.resolution));
  }
  Grid g;
  g.h = s.resolution;
  g.origin = s.min + Eigen::Vector3d::Constant(0.5 * s.resolution);
  for (int a = 0; a < 3; ++a) {
    const double cells = std::round((s.max[a] - s.min[a]) / s.resolution);
    if (!(cells >= 2) || cells > 1e5) {
      throw core::InputError("sdf extent along " + std::string(1, "xyz"[a]) +
                             " must span 2 to 100000 voxels, got " + std::to_string(cells));
    }
    g.dims[a] = static_cast<int>(cells);
  }
  if (g.count() > (int64_t(1) << 30)) throw core::InputError("sdf grid has more than 2^30 voxels");
  return g;
}

// u clamped to [0, n - 1] before the conversion to int (so far-away vertices cannot overflow).
int clampIndex(double u, int n) {
  return u > 0 ? (u < n - 1 ? int(u) : n - 1) : 0;
}

struct Triangle {
  Eigen::Vector3d p[3];
};

std::vector<Triangle> gatherTriangles(const std::vector<const TriangleMesh*>& meshes) {
  std::vector<Triangle> tris;
  for (const TriangleMesh* m : meshes) {
    for (const Eigen::Vector3i& t : m->triangles) {
      tris.push_back({{m->vertices[t[0]], m->vertices[t[1]], m->vertices[t[2]]}});
    }
  }
  return tris;
}

// Solid angle of triangle (a, b, c) seen from p, over 4 pi (Van Oosterom & Strackee 1983).
double windingOf(const Eigen::Vector3d& p, const Triangle& t) {
  const Eigen::Vector3d a = t.p[0] - p, b = t.p[1] - p, c = t.p[2] - p;
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double det = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return std::atan2(det, den) / (2 * M_PI);
}

// Closed shells: connected components of each mesh (vertices merged by exact coordinates).
struct Shells {
  std::vector<int32_t> shell_of;           // per triangle
  std::vector<std::vector<int32_t>> tris;  // per shell
  std::vector<Aabb> box;                   // per shell

  // Whether p lies inside or on a shell other than `own` (generalized winding number > 1/4).
  bool buried(const Eigen::Vector3d& p, int32_t own, const std::vector<Triangle>& all) const {
    for (size_t s = 0; s < tris.size(); ++s) {
      if (int32_t(s) == own) continue;
      const Aabb& b = box[s];
      if ((p.array() < b.min.array()).any() || (p.array() > b.max.array()).any()) continue;
      double w = 0;
      for (int32_t t : tris[s]) w += windingOf(p, all[t]);
      if (w > 0.25) return true;
    }
    return false;
  }
};

Shells findShells(const std::vector<const TriangleMesh*>& meshes,
                  const std::vector<Triangle>& all) {
  Shells out;
  int32_t first_triangle = 0;
  for (const TriangleMesh* m : meshes) {
    std::map<std::array<double, 3>, int> ids;
    std::vector<int> parent;
    std::vector<int> id(m->vertices.size());
    for (size_t v = 0; v < m->vertices.size(); ++v) {
      const Eigen::Vector3d& p = m->vertices[v];
      const auto [it, fresh] =
          ids.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, int(ids.size()));
      if (fresh) parent.push_back(it->second);
      id[v] = it->second;
    }
    const auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (const Eigen::Vector3i& t : m->triangles) {
      parent[find(id[t[1]])] = find(id[t[0]]);
      parent[find(id[t[2]])] = find(id[t[0]]);
    }
    std::map<int, int32_t> shell_of_root;
    for (size_t t = 0; t < m->triangles.size(); ++t) {
      const int root = find(id[m->triangles[t][0]]);
      const auto [it, fresh] = shell_of_root.emplace(root, int32_t(out.tris.size()));
      if (fresh) {
        out.tris.emplace_back();
        out.box.emplace_back();
      }
      const int32_t ti = first_triangle + int32_t(t);
      out.shell_of.push_back(it->second);
      out.tris[it->second].push_back(ti);
      for (const Eigen::Vector3d& q : all[ti].p) out.box[it->second].extend(q);
    }
    first_triangle += int32_t(m->triangles.size());
  }
  return out;
}

// Sign of the 2-D orientation of (P, Q, q), with q perturbed to q + (eps, eps^2). The edge is
// evaluated in a canonical direction (lexicographically smaller endpoint first) and negated for the
// other, so the two triangles sharing an edge get exactly opposite signs.
int edgeSign(double pb, double pc, double qb, double qc, double xb, double xc) {
  const bool flip = (qb < pb) || (qb == pb && qc < pc);
  if (flip) {
    std::swap(pb, qb);
    std::swap(pc, qc);
  }
  const double db = qb - pb, dc = qc - pc;
  const double e = db * (xc - pc) - dc * (xb - pb);
  int s;
  if (e != 0) {
    s = e > 0 ? 1 : -1;
  } else if (dc != 0) {
    s = dc > 0 ? -1 : 1;  // the eps term: -dc * eps
  } else {
    s = db > 0 ? 1 : (db < 0 ? -1 : 0);  // the eps^2 term: db * eps^2
  }
  return flip ? -s : s;
}

// For every voxel centre, the sum over the triangles crossed by the ray from it along +axis of
// +1/-1 (the triangle's normal along +axis / -axis) when `signed_count`, else of 1.
std::vector<int> crossingCounts(const std::vector<Triangle>& tris, const Grid& g, int axis,
                                bool signed_count) {
  const int a = axis, b = (axis + 1) % 3, c = (axis + 2) % 3;  // (b, c, a) is right-handed
  const int64_t stride[3] = {1, g.dims[0], int64_t(g.dims[0]) * g.dims[1]};
  std::vector<int> delta(g.count(), 0);
  const int nb = g.dims[b], nc = g.dims[c], na = g.dims[a];
  for (const Triangle& t : tris) {
    double lo_b = t.p[0][b], hi_b = lo_b, lo_c = t.p[0][c], hi_c = lo_c;
    for (int v = 1; v < 3; ++v) {
      lo_b = std::min(lo_b, t.p[v][b]), hi_b = std::max(hi_b, t.p[v][b]);
      lo_c = std::min(lo_c, t.p[v][c]), hi_c = std::max(hi_c, t.p[v][c]);
    }
    const int ib0 = clampIndex(std::floor((lo_b - g.origin[b]) / g.h), nb);
    const int ib1 = clampIndex(std::ceil((hi_b - g.origin[b]) / g.h), nb);
    const int ic0 = clampIndex(std::floor((lo_c - g.origin[c]) / g.h), nc);
    const int ic1 = clampIndex(std::ceil((hi_c - g.origin[c]) / g.h), nc);
    for (int ic = ic0; ic <= ic1; ++ic) {
      const double xc = g.origin[c] + g.h * ic;
      for (int ib = ib0; ib <= ib1; ++ib) {
        const double xb = g.origin[b] + g.h * ib;
        int s[3];
        for (int e = 0; e < 3; ++e) {
          const Eigen::Vector3d& P = t.p[e];
          const Eigen::Vector3d& Q = t.p[(e + 1) % 3];
          s[e] = edgeSign(P[b], P[c], Q[b], Q[c], xb, xc);
        }
        if (s[0] == 0 || s[0] != s[1] || s[1] != s[2]) continue;
        // Barycentric weights (unperturbed) for the crossing coordinate along the ray.
        double w[3], sum = 0;
        for (int e = 0; e < 3; ++e) {
          const Eigen::Vector3d& P = t.p[(e + 1) % 3];
          const Eigen::Vector3d& Q = t.p[(e + 2) % 3];
          w[e] = (Q[b] - P[b]) * (xc - P[c]) - (Q[c] - P[c]) * (xb - P[b]);
          sum += w[e];
        }
        if (sum == 0) continue;
        const double x_a = (w[0] * t.p[0][a] + w[1] * t.p[1][a] + w[2] * t.p[2][a]) / sum;
        // Centres strictly before the crossing along the ray's axis get the contribution.
        const double u = std::ceil((x_a - g.origin[a]) / g.h);
        const int below = u <= 0 ? 0 : (u >= na ? na : int(u));
        if (below == 0) continue;
        const int64_t base = ib * stride[b] + ic * stride[c];
        delta[base + (below - 1) * stride[a]] += signed_count ? s[0] : 1;
      }
    }
  }
  // Suffix sums along +axis: voxel k sees every crossing recorded at k or beyond.
  for (int ic = 0; ic < nc; ++ic) {
    for (int ib = 0; ib < nb; ++ib) {
      const int64_t base = ib * stride[b] + ic * stride[c];
      for (int k = na - 2; k >= 0; --k)
        delta[base + k * stride[a]] += delta[base + (k + 1) * stride[a]];
    }
  }
  return delta;
}

std::vector<uint8_t> voxelize(const std::vector<Triangle>& tris, const Grid& g, bool watertight) {
  std::vector<uint8_t> inside(g.count(), 0);
  if (watertight) {
    const std::vector<int> winding = crossingCounts(tris, g, 2, true);
    for (int64_t v = 0; v < g.count(); ++v) inside[v] = winding[v] >= 1;
    return inside;
  }
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<int> crossings = crossingCounts(tris, g, axis, false);
    for (int64_t v = 0; v < g.count(); ++v) inside[v] += crossings[v] & 1;
  }
  for (int64_t v = 0; v < g.count(); ++v) inside[v] = inside[v] >= 2;
  return inside;
}

// 1-D squared distance transform of f (Felzenszwalb & Huttenlocher 2012), in place; seed[q]
// becomes the seed of the parabola that is lowest at q.
void edt1d(double* f, int32_t* seed, int n, double* d, int32_t* sd, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    // z[0] = -inf, so k never drops below 0 (f is finite: "no seed" is kFar, not infinity).
    double s;
    while (true) {
      const int r = v[k];
      s = ((f[q] + double(q) * q) - (f[r] + double(r) * r)) / (2.0 * (q - r));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
    sd[q] = seed[v[k]];
  }
  std::copy(d, d + n, f);
  std::copy(sd, sd + n, seed);
}

// Exact Euclidean distance transform: for every voxel the nearest seed voxel (its index, -1 if
// there is no seed at all) and the squared distance to it in voxel units.
struct NearestSeed {
  std::vector<double> dist2;
  std::vector<int32_t> seed;
};
NearestSeed distanceTransform(const std::vector<uint8_t>& is_seed, const Grid& g) {
  const int64_t n = g.count();
  NearestSeed out;
  out.dist2.resize(n);
  out.seed.resize(n);
  for (int64_t i = 0; i < n; ++i) {
    out.dist2[i] = is_seed[i] ? 0.0 : kFar;
    out.seed[i] = is_seed[i] ? int32_t(i) : -1;
  }
  const int maxn = g.dims.maxCoeff();
  std::vector<double> line(maxn), tmp(maxn), z(maxn + 1);
  std::vector<int32_t> line_seed(maxn), tmp_seed(maxn);
  std::vector<int> v(maxn);
  const int64_t stride[3] = {1, g.dims[0], int64_t(g.dims[0]) * g.dims[1]};
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const int na = g.dims[a];
    for (int ic = 0; ic < g.dims[c]; ++ic) {
      for (int ib = 0; ib < g.dims[b]; ++ib) {
        const int64_t base = ib * stride[b] + ic * stride[c];
        for (int q = 0; q < na; ++q) {
          line[q] = out.dist2[base + q * stride[a]];
          line_seed[q] = out.seed[base + q * stride[a]];
        }
        edt1d(line.data(), line_seed.data(), na, tmp.data(), tmp_seed.data(), v.data(), z.data());
        for (int q = 0; q < na; ++q) {
          out.dist2[base + q * stride[a]] = line[q];
          out.seed[base + q * stride[a]] = line_seed[q];
        }
      }
    }
  }
  return out;
}

// The closest triangle of every voxel within kBandVoxels of one: squared distance (+inf outside
// the band) and the triangle's index (-1 outside the band).
struct Band {
  std::vector<float> dist2;
  std::vector<int32_t> triangle;
};
Band narrowBand(const std::vector<Triangle>& tris, const Grid& g) {
  const double band = kBandVoxels * g.h;
  const float band2 = float(band * band);
  Band out;
  out.dist2.assign(g.count(), std::numeric_limits<float>::infinity());
  out.triangle.assign(g.count(), -1);
  for (size_t ti = 0; ti < tris.size(); ++ti) {
    const Triangle& t = tris[ti];
    Eigen::Vector3d lo = t.p[0].cwiseMin(t.p[1]).cwiseMin(t.p[2]) - Eigen::Vector3d::Constant(band);
    Eigen::Vector3d hi = t.p[0].cwiseMax(t.p[1]).cwiseMax(t.p[2]) + Eigen::Vector3d::Constant(band);
    int i0[3], i1[3];
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      const double u0 = std::ceil((lo[a] - g.origin[a]) / g.h);
      const double u1 = std::floor((hi[a] - g.origin[a]) / g.h);
      empty |= !(u0 <= u1) || u1 < 0 || u0 > g.dims[a] - 1;
      i0[a] = clampIndex(u0, g.dims[a]);
      i1[a] = clampIndex(u1, g.dims[a]);
    }
    if (empty) continue;
    Eigen::Vector3d n = (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]);
    const double nn = n.norm();
    const bool flat = nn > 0;
    if (flat) n /= nn;
    for (int k = i0[2]; k <= i1[2]; ++k) {
      for (int j = i0[1]; j <= i1[1]; ++j) {
        int ia = i0[0], ib = i1[0];
        if (flat) {
          // Restrict the row to the slab |n.(p - p0)| < band around the triangle's plane.
          const Eigen::Vector3d p = g.origin + g.h * Eigen::Vector3d(0, j, k);
          const double base = n.dot(p - t.p[0]);
          const double step = n.x() * g.h;
          if (std::abs(step) > 1e-12 * g.h) {
            double u0 = (-band - base) / step, u1 = (band - base) / step;
            if (u0 > u1) std::swap(u0, u1);
            const double da = std::max(double(ia), std::floor(u0));
            const double db = std::min(double(ib), std::ceil(u1));
            if (!(da <= db)) continue;
            ia = int(da);
            ib = int(db);
          } else if (std::abs(base) >= band) {
            continue;
          }
        }
        const int64_t row = g.index(0, j, k);
        for (int i = ia; i <= ib; ++i) {
          const Eigen::Vector3d p = g.origin + g.h * Eigen::Vector3d(i, j, k);
          const float d2 = float(pointTriangleDistanceSquared(p, t.p[0], t.p[1], t.p[2]));
          if (d2 < band2 && d2 < out.dist2[row + i]) {
            out.dist2[row + i] = d2;
            out.triangle[row + i] = int32_t(ti);
          }
        }
      }
    }
  }
  return out;
}

Eigen::Vector3d closestOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

// FNV-1a, 64 bit.
struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof(T));
  }
};

// Checksum of the stored values: FNV-1a over 64-bit words (fast for megabytes).
uint64_t valuesChecksum(const std::vector<float>& values) {
  uint64_t h = 1469598103934665603ull;
  const size_t words = values.size() / 2;
  for (size_t w = 0; w < words; ++w) {
    uint64_t x;
    std::memcpy(&x, values.data() + 2 * w, 8);
    h = (h ^ x) * 1099511628211ull;
  }
  if (values.size() % 2) {
    uint32_t x;
    std::memcpy(&x, &values.back(), 4);
    h = (h ^ x) * 1099511628211ull;
  }
  return h;
}

struct CacheHeader {
  char magic[8];
  uint32_t version;
  uint32_t header_bytes;
  uint64_t key;
  double origin[3];
  double resolution;
  int32_t dims[3];
  int32_t reserved;
  uint64_t count;
  uint64_t checksum;
};
static_assert(sizeof(CacheHeader) == 88, "cache header layout");

std::filesystem::path cacheFile(const std::filesystem::path& dir, uint64_t key) {
  char name[64];
  std::snprintf(name, sizeof name, "sdf-%016llx.bin", static_cast<unsigned long long>(key));
  return dir / name;
}

// Reads a cache file; false (and *sdf untouched) unless everything checks out.
bool readCache(const std::filesystem::path& file, uint64_t key, const Grid& g,
               SignedDistanceField* sdf) {
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (f == nullptr) return false;
  CacheHeader hdr;
  bool ok = std::fread(&hdr, sizeof hdr, 1, f) == 1 &&
            std::memcmp(hdr.magic, kCacheMagic, sizeof kCacheMagic) == 0 &&
            hdr.version == kCacheFormatVersion && hdr.header_bytes == sizeof hdr &&
            hdr.key == key && hdr.resolution == g.h && hdr.dims[0] == g.dims[0] &&
            hdr.dims[1] == g.dims[1] && hdr.dims[2] == g.dims[2] && hdr.origin[0] == g.origin[0] &&
            hdr.origin[1] == g.origin[1] && hdr.origin[2] == g.origin[2] &&
            hdr.count == uint64_t(g.count());
  std::vector<float> values;
  if (ok) {
    values.resize(hdr.count);
    ok = std::fread(values.data(), sizeof(float), values.size(), f) == values.size() &&
         std::fgetc(f) == EOF && valuesChecksum(values) == hdr.checksum;
  }
  std::fclose(f);
  if (!ok) return false;
  sdf->origin = g.origin;
  sdf->resolution = g.h;
  sdf->dims = g.dims;
  sdf->values = std::move(values);
  return true;
}

bool writeCache(const std::filesystem::path& file, uint64_t key, const SignedDistanceField& sdf) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  const std::filesystem::path tmp =
      file.string() + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return false;
  CacheHeader hdr{};
  std::memcpy(hdr.magic, kCacheMagic, sizeof kCacheMagic);
  hdr.version = kCacheFormatVersion;
  hdr.header_bytes = sizeof hdr;
  hdr.key = key;
  for (int a = 0; a < 3; ++a) {
    hdr.origin[a] = sdf.origin[a];
    hdr.dims[a] = sdf.dims[a];
  }
  hdr.resolution = sdf.resolution;
  hdr.count = sdf.values.size();
  hdr.checksum = valuesChecksum(sdf.values);
  bool ok =
      std::fwrite(&hdr, sizeof hdr, 1, f) == 1 &&
      std::fwrite(sdf.values.data(), sizeof(float), sdf.values.size(), f) == sdf.values.size();
  ok = (std::fclose(f) == 0) && ok;
  if (ok) {
    std::filesystem::rename(tmp, file, ec);
    ok = !ec;
  }
  if (!ok) std::filesystem::remove(tmp, ec);
  return ok;
}

}  // namespace

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Voronoi-region walk (Ericson, Real-Time Collision Detection, 5.1.5).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  const double e43 = d4 - d3, e56 = d5 - d6;
  if (va <= 0 && e43 >= 0 && e56 >= 0 && e43 + e56 > 0) return b + (e43 / (e43 + e56)) * (c - b);
  const double denom = va + vb + vc;
  if (!(denom > 0)) {  // degenerate triangle: its closest point is on an edge
    const Eigen::Vector3d q[3] = {closestOnSegment(p, a, b), closestOnSegment(p, b, c),
                                  closestOnSegment(p, c, a)};
    int best = 0;
    for (int e = 1; e < 3; ++e) {
      if ((q[e] - p).squaredNorm() < (q[best] - p).squaredNorm()) best = e;
    }
    return q[best];
  }
  return a + (vb / denom) * ab + (vc / denom) * ac;
}

double pointTriangleDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (closestPointOnTriangle(p, a, b, c) - p).squaredNorm();
}

uint64_t sdfKey(const std::vector<const TriangleMesh*>& meshes, const SdfSettings& settings) {
  Fnv fnv;
  fnv.value(kSdfAlgorithmVersion);
  fnv.value(settings.resolution);
  fnv.bytes(settings.min.data(), 3 * sizeof(double));
  fnv.bytes(settings.max.data(), 3 * sizeof(double));
  fnv.value(uint64_t(meshes.size()));
  for (const TriangleMesh* m : meshes) {
    fnv.value(uint64_t(m->vertices.size()));
    for (const Eigen::Vector3d& v : m->vertices) fnv.bytes(v.data(), 3 * sizeof(double));
    fnv.value(uint64_t(m->triangles.size()));
    for (const Eigen::Vector3i& t : m->triangles) fnv.bytes(t.data(), 3 * sizeof(int));
  }
  return fnv.h;
}

SignedDistanceField buildSdf(const std::vector<const TriangleMesh*>& meshes,
                             const SdfSettings& settings, SdfBuildStats* stats) {
  const auto start = Clock::now();
  const Grid g = makeGrid(settings);
  int open = 0;
  for (const TriangleMesh* m : meshes) open += !checkWatertight(*m).watertight();
  const std::vector<Triangle> tris = gatherTriangles(meshes);
  const Shells shells = findShells(meshes, tris);

  const std::vector<uint8_t> inside = voxelize(tris, g, open == 0);
  const Band exact = narrowBand(tris, g);
  // Seeds for the outside: outside voxels in the band (their closest triangle points lie on the
  // union's surface). Seeds for the inside: all outside voxels.
  std::vector<uint8_t> outside(inside.size()), outside_band(inside.size());
  for (size_t v = 0; v < inside.size(); ++v) {
    outside[v] = !inside[v];
    outside_band[v] = !inside[v] && exact.triangle[v] >= 0;
  }
  const NearestSeed near_out = distanceTransform(outside_band, g);
  const NearestSeed near_in = distanceTransform(outside, g);

  const double h = g.h;
  const double diagonal = h * g.dims.cast<double>().norm();
  SignedDistanceField sdf;
  sdf.origin = g.origin;
  sdf.resolution = h;
  sdf.dims = g.dims;
  sdf.values.resize(g.count());
  int64_t v = 0;
  for (int k = 0; k < g.dims[2]; ++k) {
    for (int j = 0; j < g.dims[1]; ++j) {
      for (int i = 0; i < g.dims[0]; ++i, ++v) {
        const Eigen::Vector3d p = sdf.centre(i, j, k);
        const bool in_band = exact.triangle[v] >= 0;
        const double d_exact = in_band ? std::sqrt(double(exact.dist2[v])) : 0.0;
        if (!inside[v]) {
          double d = diagonal;  // nothing anywhere near: far
          if (in_band) {
            d = d_exact;
          } else if (const int32_t s = near_out.seed[v]; s >= 0) {
            // Distance to the closest triangle of the nearest seed: an upper bound, exact when
            // that triangle is also p's closest.
            const Triangle& t = tris[exact.triangle[s]];
            d = std::sqrt(pointTriangleDistanceSquared(p, t.p[0], t.p[1], t.p[2]));
          }
          sdf.values[v] = float(d);
          continue;
        }
        // Inside: `upper` is the distance to the nearest of a few known points of the union's
        // surface (the closest points of the nearest outside voxels of p and of its six
        // neighbours), so it bounds the depth from above.
        double upper = diagonal;
        int32_t tried[7];
        int n_tried = 0;
        const int neighbour[7][3] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0},
                                     {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
        for (const auto& o : neighbour) {
          const int ni = i + o[0], nj = j + o[1], nk = k + o[2];
          if (ni < 0 || nj < 0 || nk < 0 || ni >= g.dims[0] || nj >= g.dims[1] || nk >= g.dims[2]) {
            continue;
          }
          const int32_t s = near_in.seed[g.index(ni, nj, nk)];
          if (s < 0 || exact.triangle[s] < 0 ||
              std::find(tried, tried + n_tried, s) != tried + n_tried) {
            continue;
          }
          tried[n_tried++] = s;
          const Triangle& t = tris[exact.triangle[s]];
          const Eigen::Vector3d q = sdf.centre(int(s % g.dims[0]), int((s / g.dims[0]) % g.dims[1]),
                                               int(s / (int64_t(g.dims[0]) * g.dims[1])));
          upper = std::min(upper, (p - closestPointOnTriangle(q, t.p[0], t.p[1], t.p[2])).norm());
        }
        if (n_tried == 0 && near_in.seed[v] >= 0) {  // no seed in the band: the EDT estimate
          upper = h * std::sqrt(near_in.dist2[v]) - 0.5 * h;
        }
        // The exact distance can come from a triangle buried inside another shell. It is right
        // when it agrees with the bound, or else when its closest point is exposed.
        double depth = upper;
        if (in_band) {
          if (d_exact >= upper - kTrustVoxels * h) {
            depth = d_exact;
          } else {
            const int32_t ti = exact.triangle[v];
            const Triangle& t = tris[ti];
            const Eigen::Vector3d s = closestPointOnTriangle(p, t.p[0], t.p[1], t.p[2]);
            if (!shells.buried(s, shells.shell_of[ti], tris)) depth = d_exact;
          }
        }
        sdf.values[v] = float(-depth);
      }
    }
  }
  sdf.lipschitz = lipschitzBounds(sdf);
  if (stats != nullptr) {
    stats->seconds = secondsSince(start);
    stats->from_cache = false;
    stats->open_meshes = open;
  }
  return sdf;
}

double cellGradientBoundSquared(const SignedDistanceField& sdf, int i, int j, int k) {
  // Within a trilinear cell, ∂f/∂x is a bilinear blend of the cell's four x-edge differences over
  // h, so |∂f/∂x| ≤ m_x / h with m_x the largest of them; likewise for y and z.
  const int sy = sdf.dims.x(), sz = sdf.dims.x() * sdf.dims.y();
  const float* v = sdf.values.data() + i + sy * j + sz * k;
  const float c[8] = {v[0], v[1], v[sy], v[1 + sy], v[sz], v[1 + sz], v[sy + sz], v[1 + sy + sz]};
  double m[3] = {0, 0, 0};
  for (int corner = 0; corner < 8; ++corner) {
    for (int a = 0; a < 3; ++a) {
      const int bit = 1 << a;
      if (corner & bit) continue;
      m[a] = std::max(m[a], std::abs(static_cast<double>(c[corner | bit]) - c[corner]));
    }
  }
  const double inv_h2 = 1.0 / (sdf.resolution * sdf.resolution);  // as lipschitzBounds
  return (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]) * inv_h2;
}

SdfLipschitz lipschitzBounds(const SignedDistanceField& sdf) {
  constexpr int block = SdfLipschitz::kBlock;
  AUGSCOPE_CHECK(sdf.dims.minCoeff() >= 2, "dims %d %d %d", sdf.dims.x(), sdf.dims.y(),
                 sdf.dims.z());
  SdfLipschitz out;
  const Eigen::Vector3i cells = sdf.dims - Eigen::Vector3i::Ones();
  for (int a = 0; a < 3; ++a) out.blocks[a] = (cells[a] + block - 1) / block;
  const Eigen::Vector3i nb = out.blocks;
  auto blockIndex = [&nb](int bi, int bj, int bk) {
    return bi + static_cast<size_t>(nb.x()) * (bj + static_cast<size_t>(nb.y()) * bk);
  };
  // Per block: the largest squared gradient bound of its cells (a bound per cell, not per axis over
  // the block, which mixes the slopes of differently oriented surfaces and is up to √3 looser).
  std::vector<double> own(static_cast<size_t>(nb.x()) * nb.y() * nb.z(), 0.0);
  double global = 0;
  // cellGradientBoundSquared for every cell, written out over the four x-rows of a row of cells
  // (the cache loader runs this, and the general function costs more). Differences in double,
  // exact.
  const int sy = sdf.dims.x(), sz = sdf.dims.x() * sdf.dims.y();
  const double inv_h2 = 1.0 / (sdf.resolution * sdf.resolution);
  for (int k = 0; k < cells.z(); ++k) {
    for (int j = 0; j < cells.y(); ++j) {
      const float* r00 = sdf.values.data() + sy * j + sz * k;
      const float* r10 = r00 + sy;
      const float* r01 = r00 + sz;
      const float* r11 = r01 + sy;
      double* row_own = &own[blockIndex(0, j / block, k / block)];
      for (int i = 0; i < cells.x(); ++i) {
        const double a0 = r00[i], a1 = r00[i + 1], b0 = r10[i], b1 = r10[i + 1];
        const double c0 = r01[i], c1 = r01[i + 1], d0 = r11[i], d1 = r11[i + 1];
        const double mx = std::max(std::max(std::abs(a1 - a0), std::abs(b1 - b0)),
                                   std::max(std::abs(c1 - c0), std::abs(d1 - d0)));
        const double my = std::max(std::max(std::abs(b0 - a0), std::abs(b1 - a1)),
                                   std::max(std::abs(d0 - c0), std::abs(d1 - c1)));
        const double mz = std::max(std::max(std::abs(c0 - a0), std::abs(c1 - a1)),
                                   std::max(std::abs(d0 - b0), std::abs(d1 - b1)));
        const double L2 = (mx * mx + my * my + mz * mz) * inv_h2;
        double& b = row_own[i / block];
        b = std::max(b, L2);
      }
    }
  }
  for (const double b : own) global = std::max(global, b);
  // Outside the grid the clamped axes' slopes are replaced by a unit vector orthogonal to the rest,
  // which adds 1 to the squared bound; only blocks on the grid's faces hold the clamped cells.
  for (int bk = 0; bk < nb.z(); ++bk) {
    for (int bj = 0; bj < nb.y(); ++bj) {
      for (int bi = 0; bi < nb.x(); ++bi) {
        const bool face = bi == 0 || bj == 0 || bk == 0 || bi == nb.x() - 1 || bj == nb.y() - 1 ||
                          bk == nb.z() - 1;
        double& b = own[blockIndex(bi, bj, bk)];
        b = std::sqrt(b + (face ? 1.0 : 0.0));
      }
    }
  }
  out.global = std::sqrt(global + 1.0);
  out.inv_global = 1.0 / out.global;
  out.inv_dilated.assign(own.size(), 0.0);
  for (int bk = 0; bk < nb.z(); ++bk) {
    for (int bj = 0; bj < nb.y(); ++bj) {
      for (int bi = 0; bi < nb.x(); ++bi) {
        double L = 0;
        for (int dk = std::max(bk - 1, 0); dk <= std::min(bk + 1, nb.z() - 1); ++dk) {
          for (int dj = std::max(bj - 1, 0); dj <= std::min(bj + 1, nb.y() - 1); ++dj) {
            for (int di = std::max(bi - 1, 0); di <= std::min(bi + 1, nb.x() - 1); ++di) {
              L = std::max(L, own[blockIndex(di, dj, dk)]);
            }
          }
        }
        // A flat field (L = 0) changes nowhere: any reach is safe within the block's reach.
        out.inv_dilated[blockIndex(bi, bj, bk)] = L > 0 ? 1.0 / L : 1e300;
      }
    }
  }
  return out;
}

SignedDistanceField cachedSdf(const std::vector<const TriangleMesh*>& meshes,
                              const SdfSettings& settings, const std::filesystem::path& cache_dir,
                              SdfBuildStats* stats) {
  const auto start = Clock::now();
  SdfBuildStats local;
  SdfBuildStats& st = stats != nullptr ? *stats : local;
  st = SdfBuildStats{};
  if (cache_dir.empty()) return buildSdf(meshes, settings, &st);
  const Grid g = makeGrid(settings);
  const uint64_t key = sdfKey(meshes, settings);
  st.cache_file = cacheFile(cache_dir, key);
  SignedDistanceField sdf;
  std::error_code ec;
  if (std::filesystem::exists(st.cache_file, ec)) {
    if (readCache(st.cache_file, key, g, &sdf)) {
      sdf.lipschitz = lipschitzBounds(sdf);
      st.from_cache = true;
      st.seconds = secondsSince(start);
      return sdf;
    }
    st.cache_rejected = true;
  }
  sdf = buildSdf(meshes, settings, &st);
  st.cache_written = writeCache(st.cache_file, key, sdf);
  st.seconds = secondsSince(start);
  return sdf;
}

SignedDistanceField sceneSdf(const Scene& scene, const std::filesystem::path& cache_dir,
                             SdfBuildStats* stats) {
  std::vector<const TriangleMesh*> meshes;
  for (const EnvironmentMesh& m : scene.environment) meshes.push_back(&m.mesh);
  return cachedSdf(meshes, scene.sdf, cache_dir, stats);
}

std::filesystem::path defaultSdfCacheDir() {
  const auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v != nullptr ? v : "";
  };
  if (const std::string dir = env("AUGSCOPE_CACHE"); !dir.empty()) return dir;
  if (const std::string dir = env("XDG_CACHE_HOME"); !dir.empty()) {
    return std::filesystem::path(dir) / "augscope";
  }
  if (const std::string home = env("HOME"); !home.empty()) {
    return std::filesystem::path(home) / ".cache" / "augscope";
  }
  return std::filesystem::temp_directory_path() / "augscope-cache";
}

}  // namespace augment
