// The demo figure: the bundled engine bay (scene file, meshes, robot URDF) with a rope draped
// across the engine, its moved copy, a translucent target ghost, grippers, objective arrows, the
// workspace box and an SDF slice. Written to $TMPDIR/render_demo.png (look at it); the assertions
// check that each thing appears where the camera says it must.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "augment/mesh.h"
#include "augment/robot.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "augscope_version.h"
#include "render/colormap.h"
#include "render/image_io.h"
#include "render/layers.h"
#include "render/overlay.h"
#include "render/renderer.h"

namespace render {
namespace {
namespace fs = std::filesystem;

fs::path sourceDir() {
  const char* env = std::getenv("AUGSCOPE_SOURCE_DIR");
  return env ? fs::path(env) : fs::path(AUGSCOPE_SOURCE_DIR);
}

// A rope of n points draped over the engine block (top at z = 0.4) at depth y.
Points drapedRope(int n, double y, double radius) {
  Points rope;
  for (int i = 0; i < n; ++i) {
    const double x = -0.36 + 0.72 * i / (n - 1);
    const double over = std::max(0.0, std::abs(x) - 0.17);
    rope.emplace_back(x, y + 0.04 * std::sin(3 * x),
                      0.4 + radius - 1.3 * over * over - 0.25 * over);
  }
  return rope;
}

struct DemoScene {
  std::vector<std::unique_ptr<Layer>> layers;
  Points rope0, rope1;
  std::vector<Layer*> list() const {
    std::vector<Layer*> out;
    for (const auto& l : layers) out.push_back(l.get());
    return out;
  }
};

DemoScene buildDemo(const augment::Scene& scene, const augment::RobotModel& robot) {
  DemoScene d;
  std::uint16_t id = 1;
  for (const augment::EnvironmentMesh& m : scene.environment) {
    auto layer = std::make_unique<MeshLayer>(m.name, m.mesh.vertices, m.mesh.triangles, m.color);
    layer->id = id++;
    d.layers.push_back(std::move(layer));
  }
  // The robot's visual meshes at its home pose; each mesh is loaded once and placed with X_WL.
  for (const auto& [visual, X_WG] : robot.visuals(robot.homeJoints())) {
    if (visual.kind != augment::VisualGeometry::Kind::kMesh) continue;
    const augment::TriangleMesh mesh = augment::loadMesh(visual.mesh);
    Points v;
    for (const Eigen::Vector3d& p : mesh.vertices) v.push_back(p.cwiseProduct(visual.size));
    auto layer =
        std::make_unique<MeshLayer>("robot/" + visual.link, v, mesh.triangles, scene.colors.robot);
    layer->X_WL = X_WG;
    layer->id = 20;
    d.layers.push_back(std::move(layer));
  }
  const double r = scene.rope.radius;
  d.rope0 = drapedRope(scene.rope.points, 0.72, r);
  d.rope1 = drapedRope(scene.rope.points, 0.62, r);
  for (Eigen::Vector3d& p : d.rope1) p.z() += 0.06;
  auto rope = std::make_unique<TubeLayer>("rope", std::vector<Points>{d.rope0, d.rope1}, r,
                                          Colors{scene.colors.rope_first, scene.colors.rope_last});
  rope->id = 10;
  d.layers.push_back(std::move(rope));
  auto grippers = std::make_unique<PointsLayer>("grippers", Points{d.rope0.front(), d.rope0.back()},
                                                0.022, Colors{scene.colors.gripper});
  grippers->id = 11;
  d.layers.push_back(std::move(grippers));
  // Arrows: two "objectives" pushing the rope points (one colour each).
  Points origins, vectors;
  Colors colors;
  for (std::size_t i = 0; i < d.rope1.size(); i += 2) {
    origins.push_back(d.rope1[i]);
    vectors.push_back(Eigen::Vector3d(0, 0, 0.08 * std::cos(3 * d.rope1[i].x())));
    colors.push_back(hexColor("#d62728"));
    origins.push_back(d.rope1[i]);
    vectors.push_back(Eigen::Vector3d(0, -0.06, 0));
    colors.push_back(hexColor("#2ca02c"));
  }
  d.layers.push_back(std::make_unique<ArrowsLayer>("arrows", origins, vectors, colors, 1.0, 0.003));
  d.layers.push_back(std::make_unique<BoxWireframeLayer>(
      "workspace", scene.workspace.min, scene.workspace.max, Eigen::Vector3f(0.3f, 0.3f, 0.3f)));
  // The target ghost: the moved rope shifted again, translucent.
  Points ghost_points = d.rope1;
  for (Eigen::Vector3d& p : ghost_points) p += Eigen::Vector3d(0.05, -0.12, 0.05);
  auto ghost = std::make_unique<TubeLayer>("target", std::vector<Points>{ghost_points}, r,
                                           Colors{scene.colors.rope_last});
  ghost->alpha = 0.3f;
  d.layers.push_back(std::move(ghost));
  // A horizontal SDF slice at z = 0.22 through the engine, tank and pulley (coarse grid; the tank
  // body ends at z = 0.25, so a slice there would coincide with its top).
  augment::SdfSettings settings;
  settings.resolution = 0.02;
  settings.min = Eigen::Vector3d(-0.5, 0.3, 0.2);
  settings.max = Eigen::Vector3d(0.5, 1.2, 0.3);
  const augment::SignedDistanceField sdf = augment::buildSdf(scene.meshes(), settings);
  // Axis 2 (normal z): in-plane a = x (columns), b = y (rows).
  const int rows = 46, cols = 46;
  std::vector<double> values;
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      const double x = -0.45 + 0.9 * col / (cols - 1), y = 0.3 + 0.9 * row / (rows - 1);
      values.push_back(sdf.value({x, y, 0.22}));
    }
  }
  auto heat = std::make_unique<HeatmapPlaneLayer>("sdf", 2, 0.22, Eigen::Vector2d(-0.45, 0.3),
                                                  Eigen::Vector2d(0.45, 1.2), rows, cols, values,
                                                  Colormap{ColormapKind::kDiverging, -0.1, 0.1});
  heat->alpha = 0.55f;
  d.layers.push_back(std::move(heat));
  return d;
}

TEST(Demo, EngineBayFigureShowsEverythingWhereTheCameraSaysItIs) {
  const augment::Scene scene = augment::loadScene(sourceDir() / "scenes" / "engine_bay.json");
  const augment::RobotModel robot = augment::RobotModel::load(scene.robot);
  auto ctx = createOsmesaContext();
  Renderer renderer(*ctx);
  renderer.settings().background = scene.colors.background;
  DemoScene demo = buildDemo(scene, robot);
  int triangles = 0;
  for (const auto& l : demo.layers) triangles += l->triangleCount();
  EXPECT_LT(triangles, 60000);

  for (const augment::CameraPreset& preset : scene.cameras) {
    SCOPED_TRACE(preset.name);
    const Camera cam = Camera::lookAt(preset.eye, preset.target, preset.up, preset.fov_y_deg,
                                      preset.width, preset.height);
    Frame f = renderer.render(cam, demo.list(), kColor | kMask | kDepth);
    ASSERT_EQ(f.color.size(), cv::Size(preset.width, preset.height));
    // Not blank: a good part of the image is covered.
    EXPECT_GT(cv::countNonZero(f.mask > 0), f.mask.total() / 5);
    if (preset.name == "engine" || preset.name == "side") {
      // The moved rope (light blue) near its middle (a point without arrows), unoccluded.
      const Eigen::Vector2d mid = *cam.project(demo.rope1[13]);
      const int u = int(std::lround(mid.x())), v = int(std::lround(mid.y()));
      const cv::Vec4b rope = f.color.at<cv::Vec4b>(v, u);
      EXPECT_GT(rope[0], rope[2] + 80) << "BGRA " << rope;
      EXPECT_EQ(f.mask.at<uint16_t>(v, u), 10);
      // Its depth: in front of the centre line, by at most where the viewing ray enters the tube
      // (r / sin(angle between the ray and the rope)).
      const double z = (cam.X_CW() * demo.rope1[13]).z();
      const Eigen::Vector3d along = (demo.rope1[14] - demo.rope1[12]).normalized();
      const Eigen::Vector3d ray = (demo.rope1[13] - cam.eye()).normalized();
      const double entry = scene.rope.radius / ray.cross(along).norm();
      EXPECT_LT(f.depth.at<float>(v, u), z - 0.5 * scene.rope.radius);
      EXPECT_GT(f.depth.at<float>(v, u), z - entry - 1e-3);
    }
    // Each gripper is either seen at its projected pixel or hidden behind something nearer.
    for (const Eigen::Vector3d& p : {demo.rope0.front(), demo.rope0.back()}) {
      const auto g = cam.project(p);
      if (!g || g->x() < 0 || g->y() < 0 || g->x() > cam.width() - 1 || g->y() > cam.height() - 1) {
        continue;
      }
      const int u = int(std::lround(g->x())), v = int(std::lround(g->y()));
      const double z = (cam.X_CW() * p).z();
      if (f.mask.at<uint16_t>(v, u) != 11) {
        EXPECT_GT(f.depth.at<float>(v, u), 0.0f) << "gripper pixel is background";
        EXPECT_LT(f.depth.at<float>(v, u), z - 0.02) << "gripper missing but nothing in front";
      } else {
        EXPECT_NEAR(f.depth.at<float>(v, u), z - 0.022, 0.003);  // the sphere's front surface
        const cv::Vec4b c = f.color.at<cv::Vec4b>(v, u);
        EXPECT_GT(c[1], c[0] + 60);  // green
        EXPECT_GT(c[1], c[2] + 60);
      }
    }

    // Overlays as the figures will use them.
    drawTitle(f.color, "engine bay demo, camera " + preset.name);
    drawLabelledValues(f.color, {10, 60},
                       {{"bbox", "0.0120"}, {"occupancy", "3.40"}, {"total", "3.41"}});
    drawLegend(f.color, {10, 160},
               {{"occupancy", hexColor("#d62728")}, {"delta min dist", hexColor("#2ca02c")}});
    drawColorbar(f.color, {1220, 80, 18, 220}, Colormap{ColormapKind::kDiverging, -0.1, 0.1},
                 "SDF m");
    std::vector<double> a, b;
    for (int i = 0; i < 40; ++i) {
      a.push_back(2.0 * std::exp(-0.1 * i));
      b.push_back(0.05 + 0.01 * std::sin(i));
    }
    PlotOptions plot;
    plot.title = "cost per step";
    plot.marker_x = 12;
    drawInsetPlot(
        f.color, {930, 540, 340, 170},
        {{"occupancy", hexColor("#d62728"), a}, {"delta min dist", hexColor("#2ca02c"), b}}, plot);
    const fs::path out = fs::temp_directory_path() / ("render_demo_" + preset.name + ".png");
    writePng(out, f.color,
             {{"Software", std::string("augscope ") + AUGSCOPE_VERSION},
              {"scene", "engine_bay"},
              {"camera", preset.name}});
    EXPECT_EQ(readPngText(out).at("camera"), preset.name);
    writeMaskPng(fs::temp_directory_path() / ("render_demo_" + preset.name + "_mask.png"), f.mask);
    writeDepthTiff(fs::temp_directory_path() / ("render_demo_" + preset.name + "_depth.tiff"),
                   f.depth);
  }
}

}  // namespace
}  // namespace render
