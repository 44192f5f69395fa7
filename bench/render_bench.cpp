// Renderer timings at 1280x720 with 4x MSAA: a frame of the bundled engine bay (environment meshes,
// rope tubes, robot visuals, arrows, workspace box, SDF heatmap) and the floor (clear + resolve +
// readback only). Each benchmark reports median_ms over its iterations; the frame benchmark also
// reports the floor's median and the ratio frame / floor.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>

#include "augment/mesh.h"
#include "augment/robot.h"
#include "augment/scene.h"
#include "bench/wall_timing.h"
#include "render/colormap.h"
#include "render/layers.h"
#include "render/renderer.h"

namespace {

struct BenchScene {
  std::unique_ptr<render::GlContext> context;
  std::unique_ptr<render::Renderer> renderer;
  std::vector<std::unique_ptr<render::Layer>> layers;
  std::vector<render::Layer*> list;
  render::Camera camera;
  int triangles = 0;
};

render::Points rope(int n, double y, double z_lift) {
  render::Points out;
  for (int i = 0; i < n; ++i) {
    const double x = -0.36 + 0.72 * i / (n - 1);
    const double over = std::max(0.0, std::abs(x) - 0.17);
    out.emplace_back(x, y, 0.41 + z_lift - 1.3 * over * over - 0.25 * over);
  }
  return out;
}

BenchScene& scene() {
  static BenchScene s = [] {
    BenchScene b;
    const augment::Scene sc =
        augment::loadScene(std::string(AUGSCOPE_SOURCE_DIR) + "/scenes/engine_bay.json");
    b.context = render::createOsmesaContext();
    b.renderer = std::make_unique<render::Renderer>(*b.context);
    // "side" shows the bay, rope, arrows and the robot; "front" looks through the robot torso.
    const augment::CameraPreset* p = sc.camera("side");
    b.camera = render::Camera::lookAt(p->eye, p->target, p->up, p->fov_y_deg, 1280, 720);
    for (const augment::EnvironmentMesh& m : sc.environment) {
      b.layers.push_back(
          std::make_unique<render::MeshLayer>(m.name, m.mesh.vertices, m.mesh.triangles, m.color));
    }
    const augment::RobotModel robot = augment::RobotModel::load(sc.robot);
    for (const auto& [visual, X_WG] : robot.visuals(robot.homeJoints())) {
      if (visual.kind != augment::VisualGeometry::Kind::kMesh) continue;
      const augment::TriangleMesh mesh = augment::loadMesh(visual.mesh);
      render::Points v;
      for (const Eigen::Vector3d& q : mesh.vertices) v.push_back(q.cwiseProduct(visual.size));
      auto layer =
          std::make_unique<render::MeshLayer>(visual.link, v, mesh.triangles, sc.colors.robot);
      layer->X_WL = X_WG;
      b.layers.push_back(std::move(layer));
    }
    const render::Points r0 = rope(sc.rope.points, 0.72, 0.0),
                         r1 = rope(sc.rope.points, 0.62, 0.06);
    b.layers.push_back(std::make_unique<render::TubeLayer>(
        "rope", std::vector<render::Points>{r0, r1}, sc.rope.radius,
        render::Colors{sc.colors.rope_first, sc.colors.rope_last}));
    b.layers.push_back(
        std::make_unique<render::PointsLayer>("grippers", render::Points{r0.front(), r0.back()},
                                              0.022, render::Colors{sc.colors.gripper}));
    render::Points origins, vectors;
    render::Colors colors;
    for (const Eigen::Vector3d& q : r1) {
      origins.push_back(q);
      vectors.push_back(Eigen::Vector3d(0, -0.05, 0.05));
      colors.push_back(render::hexColor("#d62728"));
    }
    b.layers.push_back(std::make_unique<render::ArrowsLayer>("arrows", origins, vectors, colors));
    b.layers.push_back(std::make_unique<render::BoxWireframeLayer>(
        "workspace", sc.workspace.min, sc.workspace.max, Eigen::Vector3f(0.3f, 0.3f, 0.3f)));
    std::vector<double> values;
    for (int row = 0; row < 46; ++row) {
      for (int col = 0; col < 46; ++col)
        values.push_back(0.1 * std::sin(0.3 * row) * std::cos(0.2 * col));
    }
    auto heat = std::make_unique<render::HeatmapPlaneLayer>(
        "sdf", 2, 0.25, Eigen::Vector2d(-0.45, 0.3), Eigen::Vector2d(0.45, 1.2), 46, 46, values,
        render::Colormap{render::ColormapKind::kDiverging, -0.1, 0.1});
    heat->alpha = 0.55f;
    b.layers.push_back(std::move(heat));
    for (const auto& l : b.layers) {
      b.list.push_back(l.get());
      b.triangles += l->triangleCount();
    }
    return b;
  }();
  return s;
}

using bench::medianMs;
using bench::timeMs;

void BM_RenderFloor(benchmark::State& state) {
  BenchScene& s = scene();
  std::vector<double> ms;
  for (auto _ : state) {
    ms.push_back(timeMs([&] { benchmark::DoNotOptimize(s.renderer->clearOnly(s.camera)); }));
  }
  state.counters["median_ms"] = medianMs(ms);
}
BENCHMARK(BM_RenderFloor)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

void BM_RenderFrame(benchmark::State& state) {
  BenchScene& s = scene();
  s.renderer->render(s.camera, s.list);  // build GPU buffers outside the timing
  std::vector<double> ms;
  for (auto _ : state) {
    ms.push_back(timeMs([&] { benchmark::DoNotOptimize(s.renderer->render(s.camera, s.list)); }));
  }
  std::vector<double> floor;
  for (int i = 0; i < 15; ++i) floor.push_back(timeMs([&] { s.renderer->clearOnly(s.camera); }));
  state.counters["median_ms"] = medianMs(ms);
  state.counters["floor_ms"] = medianMs(floor);
  state.counters["ratio"] = medianMs(ms) / medianMs(floor);
  state.counters["triangles"] = s.triangles;
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_RenderFrameWithDepthAndMask(benchmark::State& state) {
  BenchScene& s = scene();
  std::vector<double> ms;
  for (auto _ : state) {
    ms.push_back(timeMs([&] {
      benchmark::DoNotOptimize(
          s.renderer->render(s.camera, s.list, render::kColor | render::kDepth | render::kMask));
    }));
  }
  state.counters["median_ms"] = medianMs(ms);
}
BENCHMARK(BM_RenderFrameWithDepthAndMask)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

// The rope changes every video frame: rebuild its tube (CPU geometry + upload) and render.
void BM_RenderFrameRebuildingRope(benchmark::State& state) {
  BenchScene& s = scene();
  render::TubeLayer* tube = nullptr;
  for (auto& l : s.layers) {
    if (l->name() == "rope") tube = dynamic_cast<render::TubeLayer*>(l.get());
  }
  std::vector<double> ms;
  int frame = 0;
  for (auto _ : state) {
    ms.push_back(timeMs([&] {
      tube->setPolylines({rope(25, 0.72, 0.001 * (frame % 10)), rope(25, 0.62, 0.06)});
      benchmark::DoNotOptimize(s.renderer->render(s.camera, s.list));
    }));
    ++frame;
  }
  state.counters["median_ms"] = medianMs(ms);
}
BENCHMARK(BM_RenderFrameRebuildingRope)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

}  // namespace

namespace {

// Process CPU milliseconds of f (with LP_NUM_THREADS=0 llvmpipe rasterizes on the calling
// thread, so this is the frame's whole cost even on a loaded machine).
template <typename F>
double cpuMs(F&& f) {
  const std::clock_t c0 = std::clock();
  f();
  return 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
}

}  // namespace

namespace {

// The same frame without multisampling (to see what 4x MSAA costs).
void BM_RenderFrameNoMsaa(benchmark::State& state) {
  BenchScene& s = scene();
  const int samples = s.renderer->settings().samples;
  s.renderer->settings().samples = 1;
  std::vector<double> ms, cpu;
  for (auto _ : state) {
    ms.push_back(
        timeMs([&] { cpu.push_back(cpuMs([&] { s.renderer->render(s.camera, s.list); })); }));
  }
  s.renderer->settings().samples = samples;
  state.counters["median_ms"] = medianMs(ms);
  state.counters["cpu_ms"] = medianMs(cpu);
}
BENCHMARK(BM_RenderFrameNoMsaa)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

}  // namespace
