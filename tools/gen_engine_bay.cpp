// gen_engine_bay: writes the bundled engine-bay meshes (assets/meshes/*.obj) in world coordinates
// (metres, z up, platform top at z = 0; the robot stands at y ~ -0.15 facing +y).
// Every part is a set of closed, outward-oriented shells (boxes and 32-segment cylinders from
// augment/mesh_shapes.h). Shells of one part may overlap but never share a vertex, so each file
// passes checkWatertight. Parts standing on the platform sink 1 cm into it, so no two faces are
// coplanar. Usage: gen_engine_bay OUT_DIR. The output is deterministic.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "augment/mesh.h"
#include "augment/mesh_shapes.h"

namespace {

using augment::TriangleMesh;
using Eigen::Vector3d;

constexpr double kSink = 0.01;  // depth by which parts standing on the platform enter it

using augment::addBox;
using augment::addBoxMinMax;
using augment::addCylinder;
using augment::rotationX;
using augment::rotationZ;

TriangleMesh platform() {
  TriangleMesh m;
  addBoxMinMax(m, {-0.5, 0.075, -0.28}, {0.5, 1.825, 0.0});
  return m;
}

// Five bumper boxes across the front edge, deepest in the middle; neighbours overlap by 1 cm.
TriangleMesh front() {
  TriangleMesh m;
  const double depth[5] = {0.10, 0.12, 0.14, 0.125, 0.105};
  const double height[5] = {0.19, 0.20, 0.21, 0.205, 0.195};
  for (int b = 0; b < 5; ++b) {
    const double x0 = -0.5 + 0.2 * b - (b > 0 ? 0.005 : 0.0);
    const double x1 = -0.5 + 0.2 * (b + 1) + (b < 4 ? 0.005 : 0.0);
    addBoxMinMax(m, {x0, 0.085, -kSink}, {x1, 0.085 + depth[b], height[b]});
  }
  return m;
}

// Engine block: body 0.29 x 0.34 x 0.30 on two mount rails running along the body's x axis, with a
// 6 cm clear tunnel between the rails under the body; four lift tabs on top. Yawed 0.2 rad about z
// around (0, 0.75).
TriangleMesh engine() {
  TriangleMesh m;
  const Eigen::Matrix3d R = rotationZ(0.2);
  const Vector3d c(0.0, 0.75, 0.0);
  const double tunnel = 0.06;                               // clear height under the body
  auto box = [&](const Vector3d& lo, const Vector3d& hi) {  // in the engine frame
    addBox(m, c + R * (0.5 * (lo + hi)), 0.5 * (hi - lo), R);
  };
  box({-0.145, -0.17, tunnel}, {0.145, 0.17, tunnel + 0.30});  // body
  // Mount rails (5 cm wide), entering the body by 1 cm and the platform by kSink.
  box({-0.16, -0.165, -kSink}, {0.16, -0.115, tunnel + 0.01});
  box({-0.16, 0.115, -kSink}, {0.16, 0.165, tunnel + 0.01});
  // Lift tabs 0.10 x 0.09, standing 4 cm above the top, 1 cm inside it.
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      const Vector3d centre(0.08 * sx, 0.11 * sy, tunnel + 0.30 + 0.015);
      box(centre - Vector3d(0.05, 0.045, 0.025), centre + Vector3d(0.05, 0.045, 0.025));
    }
  }
  return m;
}

// Coolant tank 0.2 x 0.3 x 0.25 on the left (x ~ -0.34) behind the engine's left side, with a
// filler tube (r 3.5 cm) standing 8 cm above its top near the front edge.
TriangleMesh tank() {
  TriangleMesh m;
  addBoxMinMax(m, {-0.44, 0.84, -kSink}, {-0.24, 1.14, 0.25});
  addCylinder(m, {-0.36, 0.92, 0.20}, {-0.36, 0.92, 0.33}, 0.035);
  return m;
}

// Pulley r 7 cm, 6 cm long, axis along x, on a vertical bracket plate 0.04 x 0.16 x 0.31 at the
// right front of the engine.
TriangleMesh pulley() {
  TriangleMesh m;
  addBoxMinMax(m, {0.35, 0.47, -kSink}, {0.39, 0.63, 0.30});
  addCylinder(m, {0.29, 0.55, 0.22}, {0.355, 0.55, 0.22}, 0.07);
  return m;
}

// Alternator: a 0.18 x 0.20 x 0.18 box on the right (x ~ +0.33) behind the pulley.
TriangleMesh alternator() {
  TriangleMesh m;
  addBoxMinMax(m, {0.24, 0.86, -kSink}, {0.42, 1.06, 0.18});
  return m;
}

// Open hood: a 1.0 x 0.672 x 0.03 plate rising from (y 1.30, z 0.10) to (y 1.80, z 0.55), held by
// two posts at its back corners.
TriangleMesh hood() {
  TriangleMesh m;
  const Vector3d lower(0.0, 1.30, 0.10), upper(0.0, 1.80, 0.55);
  const Vector3d along = upper - lower;
  const double angle = std::atan2(along.z(), along.y());
  addBox(m, 0.5 * (lower + upper), Vector3d(0.5, 0.5 * along.norm(), 0.015), rotationX(angle));
  for (int sx = -1; sx <= 1; sx += 2) {
    const double x = 0.44 * sx;
    addBoxMinMax(m, {x - 0.02, 1.73, -kSink}, {x + 0.02, 1.77, 0.50});
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out = argv[1];
  try {
    std::filesystem::create_directories(out);
    const struct {
      const char* name;
      TriangleMesh mesh;
    } parts[] = {{"platform", platform()}, {"front", front()},   {"engine", engine()},
                 {"tank", tank()},         {"pulley", pulley()}, {"alternator", alternator()},
                 {"hood", hood()}};
    for (const auto& part : parts) {
      const augment::WatertightReport report = augment::checkWatertight(part.mesh);
      if (!report.watertight() || report.degenerate_triangles != 0) {
        std::fprintf(stderr, "%s: not watertight (boundary %d, nonmanifold %d, misoriented %d)\n",
                     part.name, report.boundary_edges, report.nonmanifold_edges,
                     report.misoriented_edges);
        return 1;
      }
      const std::filesystem::path file = out / (std::string(part.name) + ".obj");
      augment::saveObj(part.mesh, file);
      const augment::Aabb box = augment::bounds(part.mesh);
      std::printf("%-11s %5zu triangles  x [%6.3f %6.3f]  y [%6.3f %6.3f]  z [%6.3f %6.3f]\n",
                  part.name, part.mesh.triangles.size(), box.min.x(), box.max.x(), box.min.y(),
                  box.max.y(), box.min.z(), box.max.z());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gen_engine_bay: %s\n", e.what());
    return 1;
  }
  return 0;
}
