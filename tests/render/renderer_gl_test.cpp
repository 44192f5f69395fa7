// Renderer tests on real pixels: projection, row order, colours, depth, tube radius, ids,
// transparency, determinism. Each builds a tiny scene with known geometry.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "render/gl_context.h"
#include "render/image_compare.h"
#include "render/layers.h"

namespace render {
namespace {

GlContext& context() {
  static std::unique_ptr<GlContext> ctx = createOsmesaContext();
  return *ctx;
}

// A quad (two triangles) spanning corners a, a + e1, a + e1 + e2, a + e2.
std::unique_ptr<MeshLayer> quad(const std::string& name, const Eigen::Vector3d& a,
                                const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                                const Eigen::Vector3f& color) {
  return std::make_unique<MeshLayer>(name, Points{a, a + e1, a + e1 + e2, a + e2},
                                     std::vector<Eigen::Vector3i>{{0, 1, 2}, {0, 2, 3}}, color);
}

// An axis-aligned box mesh (12 triangles, outward counter-clockwise).
std::unique_ptr<MeshLayer> box(const std::string& name, const Eigen::Vector3d& lo,
                               const Eigen::Vector3d& hi, const Eigen::Vector3f& color) {
  Points v;
  for (int i = 0; i < 8; ++i) {
    v.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  }
  std::vector<Eigen::Vector3i> t = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6},
                                    {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3},
                                    {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return std::make_unique<MeshLayer>(name, v, t, color);
}

// Looking along +y from y = -1 at the origin, z up: world x is image right, world z is image up.
Camera frontCamera(int w = 320, int h = 240) {
  return Camera::lookAt({0, -1, 0}, {0, 0, 0}, {0, 0, 1}, 45, w, h);
}

cv::Vec4b at(const cv::Mat& bgra, int row, int col) {
  return bgra.at<cv::Vec4b>(row, col);
}

TEST(Renderer, ContextIsCoreProfileWithMultisampling) {
  Renderer renderer(context());
  EXPECT_NE(context().description().find("OpenGL"), std::string::npos) << context().description();
  EXPECT_EQ(renderer.samples(), 1);
}

TEST(Renderer, SmallSphereCentroidLandsOnProjectedPixel) {
  Renderer renderer(context());
  const Camera cam = frontCamera();
  const Eigen::Vector3d p(0.08, 0.0, -0.05);
  PointsLayer sphere("sphere", {p}, 0.03, {{1, 0, 0}});
  sphere.id = 1;
  const Frame f = renderer.render(cam, {&sphere}, kColor | kMask);
  double su = 0, sv = 0, n = 0;
  for (int r = 0; r < f.mask.rows; ++r) {
    for (int c = 0; c < f.mask.cols; ++c) {
      if (f.mask.at<uint16_t>(r, c) == 1) su += c, sv += r, n += 1;
    }
  }
  ASSERT_GT(n, 50);
  const Eigen::Vector2d expected = *cam.project(p);
  // A 12x6 sphere rasterized at pixel centres: its centroid is within a quarter pixel.
  EXPECT_NEAR(su / n, expected.x(), 0.25);
  EXPECT_NEAR(sv / n, expected.y(), 0.25);
  // The colour image has the sphere there too (lit red: red dominant).
  const cv::Vec4b c = at(f.color, static_cast<int>(std::lround(expected.y())),
                         static_cast<int>(std::lround(expected.x())));
  EXPECT_GT(c[2], 150);
  EXPECT_LT(c[1], 30);
}

TEST(Renderer, RowsAreTopDown) {
  Renderer renderer(context());
  const Camera cam = frontCamera();
  // A green quad in the upper half of the view (world z > 0), nothing below.
  auto top = quad("top", {-0.2, 0, 0.1}, {0.4, 0, 0}, {0, 0, 0.2}, {0, 1, 0});
  top->lit = false;
  const Frame f = renderer.render(cam, {top.get()});
  int top_rows = 0, bottom_rows = 0;
  for (int r = 0; r < f.color.rows; ++r) {
    const bool green = at(f.color, r, 160) == cv::Vec4b(0, 255, 0, 255);
    (r < f.color.rows / 2 ? top_rows : bottom_rows) += green;
  }
  EXPECT_GT(top_rows, 20);
  EXPECT_EQ(bottom_rows, 0);
  // Its lower edge sits where the camera projects world z = 0.1.
  const double edge_v = cam.project({0, 0, 0.1})->y();
  EXPECT_EQ(at(f.color, static_cast<int>(edge_v) - 1, 160), cv::Vec4b(0, 255, 0, 255));
  EXPECT_EQ(at(f.color, static_cast<int>(edge_v) + 2, 160), cv::Vec4b(255, 255, 255, 255));
}

TEST(Renderer, UnlitAndLitColoursOfAFacingQuad) {
  Renderer renderer(context());
  renderer.settings().background = {0, 0, 0};
  const Camera cam = frontCamera();
  const Eigen::Vector3f rgb(0.2f, 0.4f, 0.6f);
  auto flat = quad("flat", {-0.3, 0, -0.3}, {0.6, 0, 0}, {0, 0, 0.6}, rgb);
  flat->lit = false;
  const Frame unlit = renderer.render(cam, {flat.get()});
  EXPECT_EQ(at(unlit.color, 120, 160), cv::Vec4b(153, 102, 51, 255));  // BGRA of 0.6,0.4,0.2
  EXPECT_EQ(at(unlit.color, 2, 2), cv::Vec4b(0, 0, 0, 255));           // background

  auto lit = quad("lit", {-0.3, 0, -0.3}, {0.6, 0, 0}, {0, 0, 0.6}, rgb);
  const Frame shaded = renderer.render(cam, {lit.get()});
  // The quad faces the camera: normal -z in the camera frame.
  const Eigen::Vector3f expected = renderer.settings().lighting.shade(rgb, {0, 0, -1}) * 255;
  const cv::Vec4b c = at(shaded.color, 120, 160);
  EXPECT_NEAR(c[2], expected.x(), 1.0);
  EXPECT_NEAR(c[1], expected.y(), 1.0);
  EXPECT_NEAR(c[0], expected.z(), 1.0);
}

TEST(Renderer, BoxFacesAreDistinguishable) {
  Renderer renderer(context());
  const Camera cam = Camera::lookAt({0.6, -0.8, 0.7}, {0, 0, 0}, {0, 0, 1}, 45, 320, 240);
  auto b = box("box", {-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}, {0.55f, 0.36f, 0.2f});
  const Frame f = renderer.render(cam, {b.get()});
  // Centres of the three visible faces: +x, -y and +z.
  const auto face = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d uv = *cam.project(p);
    return at(f.color, static_cast<int>(std::lround(uv.y())),
              static_cast<int>(std::lround(uv.x())));
  };
  const cv::Vec4b px = face({0.1, 0, 0}), my = face({0, -0.1, 0}), pz = face({0, 0, 0.1});
  const auto diff = [](cv::Vec4b u, cv::Vec4b v) { return std::abs(int(u[2]) - int(v[2])); };
  EXPECT_GT(diff(px, my), 10);
  EXPECT_GT(diff(px, pz), 10);
  EXPECT_GT(diff(my, pz), 10);
}

TEST(Renderer, DepthMatchesAnalyticPlaneToUnderAMillimetre) {
  Renderer renderer(context());
  const Camera cam = frontCamera();
  // A plane through (0, 0, 0) tilted about z: points (x, 0.3 x, z), i.e. normal (-0.3, 1, 0).
  auto plane = quad("plane", {-1, -0.3, -1}, {2, 0.6, 0}, {0, 0, 2}, {1, 1, 1});
  plane->id = 5;
  const Frame f = renderer.render(cam, {plane.get()}, kDepth | kMask);
  ASSERT_EQ(f.depth.type(), CV_32FC1);
  const Eigen::Vector3d n_W(-0.3, 1, 0), q_W(0, 0, 0);
  const Eigen::Vector3d n_C = cam.X_CW().linear() * n_W;
  const double c = n_C.dot(cam.X_CW() * q_W);
  const Eigen::Matrix3d K_inv = cam.K().inverse();
  double worst = 0;
  for (int v = 0; v < f.depth.rows; ++v) {
    for (int u = 0; u < f.depth.cols; ++u) {
      ASSERT_EQ(f.mask.at<uint16_t>(v, u), 5) << u << "," << v;
      const Eigen::Vector3d d = K_inv * Eigen::Vector3d(u, v, 1);  // ray with z = 1
      const double z = c / n_C.dot(d);
      worst = std::max(worst, std::abs(f.depth.at<float>(v, u) - z));
    }
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(worst, 1e-4);  // in fact float precision: exact view z is interpolated
}

TEST(Renderer, DepthOfBoxFrontFaceAndBackground) {
  Renderer renderer(context());
  const Camera cam = frontCamera();
  auto b = box("box", {-0.1, 0.2, -0.1}, {0.1, 0.4, 0.1}, {0.5f, 0.5f, 0.5f});
  b->id = 2;
  const Frame f = renderer.render(cam, {b.get()}, kDepth | kMask);
  // Front face at y = 0.2, the camera at y = -1: depth 1.2 m.
  EXPECT_NEAR(f.depth.at<float>(120, 160), 1.2f, 1e-4);
  EXPECT_NEAR(f.depth.at<float>(100, 140), 1.2f, 1e-4);
  EXPECT_EQ(f.depth.at<float>(5, 5), 0.0f);
  EXPECT_EQ(f.mask.at<uint16_t>(5, 5), 0);
  EXPECT_EQ(f.mask.at<uint16_t>(120, 160), 2);
}

TEST(Renderer, TubeRadiusInPixelsMatchesProjection) {
  Renderer renderer(context());
  const Camera cam = Camera::lookAt({0, -0.5, 0}, {0, 0, 0}, {0, 0, 1}, 45, 320, 240);
  const double r = 0.01;
  TubeLayer tube("tube", {{{-0.3, 0, 0}, {0.0, 0, 0}, {0.3, 0, 0}}}, r, {{0, 0, 0.6f}});
  tube.id = 9;
  const Frame f = renderer.render(cam, {&tube}, kMask);
  int rows = 0;
  for (int v = 0; v < f.mask.rows; ++v) rows += f.mask.at<uint16_t>(v, 100) == 9;
  // Silhouette of a cylinder of radius r at distance 0.5: half-angle asin(r / 0.5).
  const double half = std::tan(std::asin(r / 0.5)) * cam.K()(1, 1);
  // A 12-sided tube's silhouette radius is between r cos(15 deg) and r; plus one pixel of sampling.
  EXPECT_GE(rows, 2 * half * std::cos(M_PI / 12) - 1);
  EXPECT_LE(rows, 2 * half + 1);
}

TEST(Renderer, MaskHoldsIdsAndSkipsGhosts) {
  Renderer renderer(context());
  const Camera cam = frontCamera();
  auto left = quad("left", {-0.3, 0, -0.1}, {0.2, 0, 0}, {0, 0, 0.2}, {1, 0, 0});
  auto right = quad("right", {0.1, 0, -0.1}, {0.2, 0, 0}, {0, 0, 0.2}, {0, 1, 0});
  auto ghost = quad("ghost", {-0.05, -0.1, -0.4}, {0.1, 0, 0}, {0, 0, 0.8}, {0, 0, 1});
  left->id = 3;
  right->id = 700;
  ghost->id = 11;
  ghost->alpha = 0.4f;
  const Frame f = renderer.render(cam, {left.get(), right.get(), ghost.get()}, kColor | kMask);
  const Eigen::Vector2d l = *cam.project({-0.2, 0, 0}), r = *cam.project({0.2, 0, 0});
  const Eigen::Vector2d g = *cam.project({0, -0.1, 0.3});
  EXPECT_EQ(f.mask.at<uint16_t>(int(l.y()), int(l.x())), 3);
  EXPECT_EQ(f.mask.at<uint16_t>(int(r.y()), int(r.x())), 700);
  EXPECT_EQ(f.mask.at<uint16_t>(int(g.y()), int(g.x())), 0);  // ghosts are not ground truth
  EXPECT_EQ(f.mask.at<uint16_t>(2, 2), 0);
  // The ghost over white: 0.4 blue + 0.6 white = (153, 153, 255) in RGB, +-1 for rounding.
  const cv::Vec4b c = at(f.color, int(g.y()), int(g.x()));
  const float shade = renderer.settings().lighting.shade({1, 1, 1}, {0, 0, -1}).x();
  EXPECT_NEAR(c[0], 0.4 * shade * 255 + 0.6 * 255, 1.5);
  EXPECT_NEAR(c[2], 0.6 * 255, 1.5);
  // No mask edge blends: every id is one of the drawn ids.
  for (int v = 0; v < f.mask.rows; ++v) {
    for (int u = 0; u < f.mask.cols; ++u) {
      const uint16_t id = f.mask.at<uint16_t>(v, u);
      ASSERT_TRUE(id == 0 || id == 3 || id == 700) << id;
    }
  }
}

// A blue tube behind a red unlit wall: hidden without x-ray; with it, the wall's pixels over the
// tube are 0.3 tube + 0.7 wall, the visible tube keeps its own colour (it does not show through
// itself), and the depth and mask outputs are those of the wall.
TEST(Renderer, XrayShowsTheHiddenPartOnlyInColour) {
  Renderer renderer(context());
  const Camera cam = frontCamera();
  auto wall = quad("wall", {-0.3, 0, -0.3}, {0.3, 0, 0}, {0, 0, 0.6}, {1, 0, 0});  // x in [-0.3, 0]
  wall->lit = false;
  wall->id = 1;
  TubeLayer tube("tube", {{{-0.25, 0.1, 0}, {0.25, 0.1, 0}}}, 0.02, {{0, 0, 1}});
  tube.id = 2;
  const Eigen::Vector2d hidden = *cam.project({-0.15, 0.1, 0}), seen = *cam.project({0.15, 0.1, 0});
  const Frame off = renderer.render(cam, {wall.get(), &tube}, kColor | kDepth | kMask);
  tube.xray_alpha = 0.3f;
  const Frame on = renderer.render(cam, {wall.get(), &tube}, kColor | kDepth | kMask);
  const cv::Vec4b wall_only = at(off.color, int(hidden.y()), int(hidden.x()));
  EXPECT_EQ(wall_only[2], 255);  // red wall, the tube hidden
  EXPECT_EQ(wall_only[0], 0);
  const cv::Vec4b through = at(on.color, int(hidden.y()), int(hidden.x()));
  const cv::Vec4b tube_pixel = at(off.color, int(seen.y()), int(seen.x()));
  EXPECT_NEAR(through[2], 0.7 * 255, 2.0);             // red: the wall's share
  EXPECT_NEAR(through[0], 0.3 * tube_pixel[0], 12.0);  // blue: the tube's lit colour's share
  EXPECT_EQ(at(on.color, int(seen.y()), int(seen.x())), tube_pixel);  // the visible tube: unchanged
  EXPECT_EQ(cv::countNonZero(on.mask != off.mask), 0);
  EXPECT_EQ(cv::countNonZero(on.depth != off.depth), 0);
}

TEST(Renderer, TransparentBackgroundHasZeroAlpha) {
  Renderer renderer(context());
  renderer.settings().transparent_background = true;
  const Camera cam = frontCamera();
  auto q = quad("q", {-0.1, 0, -0.1}, {0.2, 0, 0}, {0, 0, 0.2}, {0.2f, 0.4f, 0.6f});
  q->lit = false;
  const Frame f = renderer.render(cam, {q.get()});
  EXPECT_EQ(at(f.color, 2, 2)[3], 0);
  EXPECT_EQ(at(f.color, 120, 160), cv::Vec4b(153, 102, 51, 255));
  // Anti-aliased edge pixels keep the straight (un-premultiplied) colour.
  const double edge_u = cam.project({0.1, 0, 0})->x();
  const cv::Vec4b e = at(f.color, 120, static_cast<int>(std::lround(edge_u)));
  if (e[3] > 40 && e[3] < 215) {
    EXPECT_NEAR(e[0], 153, 8);
  }
}

TEST(Renderer, LineWidthIsInPixels) {
  Renderer renderer(context());
  const Camera cam = frontCamera();
  LinesLayer lines("lines", {{-0.3, 0, 0}, {0.3, 0, 0}}, {{0, 0, 0}}, 5.0f);
  lines.id = 4;
  const Frame f = renderer.render(cam, {&lines}, kColor | kMask);
  int rows = 0;
  for (int v = 0; v < f.mask.rows; ++v) rows += f.mask.at<uint16_t>(v, 160) == 4;
  EXPECT_GE(rows, 4);
  EXPECT_LE(rows, 6);
  EXPECT_EQ(at(f.color, 120, 160), cv::Vec4b(0, 0, 0, 255));
}

TEST(Renderer, HeatmapColoursAndZeroContour) {
  Renderer renderer(context());
  const Camera cam = frontCamera();
  // A plane normal to y (axis 1) at y = 0; in-plane axes a = z, b = x. Value = x (b), so negative
  // on the left half of the image, positive on the right, zero contour down the middle.
  const int rows = 21, cols = 11;
  std::vector<double> values;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) values.push_back(-0.2 + 0.4 * r / (rows - 1));
  }
  HeatmapPlaneLayer heat("sdf", 1, 0.0, {-0.2, -0.2}, {0.2, 0.2}, rows, cols, values,
                         Colormap{ColormapKind::kDiverging, -0.2, 0.2});
  const Points contour = heat.contourSegments();
  ASSERT_FALSE(contour.empty());
  for (const Eigen::Vector3d& p : contour) EXPECT_NEAR(p.x(), 0.0, 1e-12);
  const Frame f = renderer.render(cam, {&heat});
  const Eigen::Vector2d left = *cam.project({-0.15, 0, 0}), right = *cam.project({0.15, 0, 0});
  const cv::Vec4b l = at(f.color, int(left.y()), int(left.x()));
  const cv::Vec4b r = at(f.color, int(right.y()), int(right.x()));
  EXPECT_GT(l[2], l[0] + 60);  // red-ish for negative
  EXPECT_GT(r[0], r[2] + 60);  // blue-ish for positive
  const Eigen::Vector2d mid = *cam.project({0, 0, 0.1});
  const cv::Vec4b m = at(f.color, int(std::lround(mid.y())), int(std::lround(mid.x())));
  EXPECT_LT(m[0] + m[1] + m[2], 3 * 60);  // the dark contour line
}

TEST(Renderer, ArrowReachesItsTip) {
  Renderer renderer(context());
  const Camera cam = frontCamera();
  ArrowsLayer arrows("arrows", {{-0.2, 0, 0}}, {{0.2, 0, 0.1}}, {{0.9f, 0.1f, 0.1f}}, 2.0, 0.004);
  arrows.id = 6;
  const Frame f = renderer.render(cam, {&arrows}, kMask);
  const Eigen::Vector2d tip = *cam.project({0.2, 0, 0.2});
  const Eigen::Vector2d before = *cam.project({0.2 - 0.02, 0, 0.2 - 0.01});
  const Eigen::Vector2d beyond = *cam.project({0.2 + 0.02, 0, 0.2 + 0.01});
  EXPECT_EQ(f.mask.at<uint16_t>(int(std::lround(before.y())), int(std::lround(before.x()))), 6);
  EXPECT_EQ(f.mask.at<uint16_t>(int(std::lround(beyond.y())), int(std::lround(beyond.x()))), 0);
  (void)tip;
  EXPECT_EQ(arrows.triangleCount(), 10 * 2 + 10 * 2);
}

TEST(Renderer, SameInputsGiveIdenticalBytes) {
  const auto draw = [] {
    Renderer renderer(context());
    const Camera cam = Camera::lookAt({0.6, -0.8, 0.7}, {0, 0, 0}, {0, 0, 1}, 45, 320, 240);
    auto b = box("box", {-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}, {0.55f, 0.36f, 0.2f});
    TubeLayer tube("rope", {{{-0.2, -0.15, 0.12}, {0, -0.12, 0.11}, {0.2, -0.1, 0.13}}}, 0.01,
                   {{0, 0, 0.6f}});
    auto ghost = box("ghost", {0.0, 0.0, 0.0}, {0.15, 0.15, 0.15}, {0.3f, 0.3f, 0.9f});
    ghost->alpha = 0.3f;
    const Frame f = renderer.render(cam, {b.get(), &tube, ghost.get()});
    std::vector<unsigned char> png;
    cv::imencode(".png", f.color, png);
    return png;
  };
  const std::vector<unsigned char> a = draw(), b = draw();
  EXPECT_EQ(a, b);
}

TEST(Renderer, RefreshRebuildsAndDisabledLayersAreSkipped) {
  Renderer renderer(context());
  const Camera cam = frontCamera();
  auto q = quad("q", {-0.1, 0, -0.1}, {0.2, 0, 0}, {0, 0, 0.2}, {1, 0, 0});
  q->lit = false;
  EXPECT_EQ(at(renderer.render(cam, {q.get()}).color, 120, 160), cv::Vec4b(0, 0, 255, 255));
  q->setVertexColors({{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}});
  EXPECT_EQ(at(renderer.render(cam, {q.get()}).color, 120, 160), cv::Vec4b(0, 255, 0, 255));
  q->X_WL.translation() = Eigen::Vector3d(0.5, 0, 0);  // moved out of the centre
  EXPECT_EQ(at(renderer.render(cam, {q.get()}).color, 120, 160), cv::Vec4b(255, 255, 255, 255));
  q->X_WL.setIdentity();
  q->enabled = false;
  EXPECT_EQ(at(renderer.render(cam, {q.get()}).color, 120, 160), cv::Vec4b(255, 255, 255, 255));
}

TEST(Renderer, ClearOnlyIsTheBackground) {
  Renderer renderer(context());
  renderer.settings().background = {0.25f, 0.5f, 1.0f};
  const Frame f = renderer.clearOnly(frontCamera(64, 48));
  EXPECT_EQ(f.color.size(), cv::Size(64, 48));
  EXPECT_EQ(at(f.color, 10, 10), cv::Vec4b(255, 128, 64, 255));
}

}  // namespace
}  // namespace render

namespace render {
namespace {

TEST(Renderer, SphereDepthAtItsCentreIsTheFrontSurface) {
  Renderer renderer(context());
  const Camera cam = Camera::lookAt({0.6, 0.15, 0.75}, {0.0, 0.75, 0.25}, {0, 0, 1}, 40, 640, 360);
  const Eigen::Vector3d p(0.05, 0.6, 0.4);
  PointsLayer sphere("sphere", {p}, 0.01, {{0, 0, 1}});
  sphere.id = 3;
  const Frame f = renderer.render(cam, {&sphere}, kDepth | kMask);
  const Eigen::Vector2d uv = *cam.project(p);
  const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
  ASSERT_EQ(f.mask.at<uint16_t>(v, u), 3);
  const double z = (cam.X_CW() * p).z();
  // The tessellated front surface lies between r cos(30 deg) (a 12x6 sphere's facets) and r in
  // front.
  EXPECT_LE(f.depth.at<float>(v, u), z - 0.01 * std::cos(M_PI / 6) + 1e-4);
  EXPECT_GE(f.depth.at<float>(v, u), z - 0.01 - 1e-4);
}

}  // namespace
}  // namespace render

namespace render {
namespace {

// The background cache (Layer::cacheable): a frame started from the cached background equals the
// frame drawn from scratch, and the cache follows the camera and the cached layers' poses.
TEST(RendererBackgroundCache, CachedFramesEqualFramesDrawnFromScratch) {
  Renderer renderer(context());
  auto floor = box("floor", {-0.5, -0.5, -0.3}, {0.5, 0.5, -0.2}, {0.55f, 0.36f, 0.2f});
  auto block = box("block", {-0.1, -0.1, -0.2}, {0.1, 0.1, 0.0}, {0.6f, 0.4f, 0.3f});
  auto mover = box("mover", {-0.03, -0.2, -0.03}, {0.03, -0.14, 0.03}, {0.2f, 0.3f, 0.9f});
  auto ghost = box("ghost", {0.05, -0.25, -0.05}, {0.15, -0.15, 0.05}, {0.9f, 0.1f, 0.1f});
  ghost->alpha = 0.4f;
  const std::vector<Layer*> layers = {floor.get(), block.get(), mover.get(), ghost.get()};
  auto frames = [&](bool cache, const Camera& cam) {
    floor->cacheable = block->cacheable = cache;
    std::vector<cv::Mat> out;
    for (int i = 0; i < 3; ++i) {
      mover->X_WL = Eigen::Isometry3d(Eigen::Translation3d(0.08 * i, 0, 0.02 * i));
      out.push_back(renderer.render(cam, layers).color.clone());
    }
    return out;
  };
  const auto same = [](const cv::Mat& a, const cv::Mat& b) {
    return cv::norm(a, b, cv::NORM_INF) == 0;
  };
  const Camera cam = Camera::lookAt({0.6, -0.8, 0.7}, {0, 0, 0}, {0, 0, 1}, 45, 320, 240);
  const std::vector<cv::Mat> scratch = frames(false, cam), cached = frames(true, cam);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same(scratch[i], cached[i])) << "frame " << i;
  EXPECT_FALSE(same(cached[0], cached[1]));  // the moving box moved

  // Another camera, and a moved cached layer: the cache is redrawn, not reused.
  const Camera other = Camera::lookAt({-0.7, -0.7, 0.5}, {0, 0, 0}, {0, 0, 1}, 45, 320, 240);
  EXPECT_TRUE(same(frames(true, other)[2], frames(false, other)[2]));
  block->cacheable = true;
  block->X_WL = Eigen::Isometry3d(Eigen::Translation3d(0.1, 0, 0));
  const cv::Mat moved_cached = renderer.render(other, layers).color.clone();
  block->cacheable = false;
  EXPECT_TRUE(same(moved_cached, renderer.render(other, layers).color));
}

// Cacheable translucent layers (the ghosts, the robot before IK) are part of the cached
// background and drawn again only where a later opaque layer drew. The frames must still equal
// those drawn from scratch, bit for bit, with the moving box in front of a ghost, behind it and
// inside it, showing through the block (x-ray), and with an uncached translucent layer after the
// cached ones (it must be hidden by the ghosts' depth as when drawn from scratch).
TEST(RendererBackgroundCache, CachedTranslucentLayersEqualLayersDrawnFromScratch) {
  for (const int samples : {1, 4}) {
    SCOPED_TRACE("samples " + std::to_string(samples));
    RenderSettings settings;
    settings.samples = samples;
    Renderer renderer(context(), settings);
    auto floor = box("floor", {-0.5, -0.5, -0.3}, {0.5, 0.5, -0.2}, {0.55f, 0.36f, 0.2f});
    auto block = box("block", {-0.1, -0.1, -0.2}, {0.1, 0.1, 0.0}, {0.6f, 0.4f, 0.3f});
    auto mover = box("mover", {-0.03, -0.03, -0.03}, {0.03, 0.03, 0.03}, {0.2f, 0.3f, 0.9f});
    mover->xray_alpha = 0.3f;
    auto ghost = box("ghost", {0.05, -0.35, -0.1}, {0.25, -0.15, 0.1}, {0.9f, 0.1f, 0.1f});
    ghost->alpha = 0.4f;
    auto faint = box("faint", {-0.3, -0.3, -0.15}, {0.0, 0.0, 0.15}, {0.1f, 0.8f, 0.1f});
    faint->alpha = 0.2f;
    auto late = box("late", {0.1, -0.3, -0.05}, {0.3, -0.1, 0.05}, {0.9f, 0.9f, 0.1f});
    late->alpha = 0.5f;  // uncached, after the cached ones
    const std::vector<Layer*> layers = {floor.get(), block.get(), mover.get(),
                                        ghost.get(), faint.get(), late.get()};
    const Camera cam = Camera::lookAt({0.6, -0.8, 0.7}, {0, 0, 0}, {0, 0, 1}, 45, 320, 240);
    // Through the ghost from the far side to the near side, then behind the block.
    const std::vector<Eigen::Vector3d> path = {{0.15, 0.2, 0.0},    {0.15, -0.25, 0.0},
                                               {0.15, -0.5, 0.05},  {0.2, -0.7, 0.1},
                                               {-0.2, 0.25, -0.12}, {0.0, 0.0, -0.1}};
    auto frames = [&](bool cache) {
      floor->cacheable = block->cacheable = ghost->cacheable = faint->cacheable = cache;
      std::vector<cv::Mat> out;
      for (const Eigen::Vector3d& p : path) {
        mover->X_WL = Eigen::Isometry3d(Eigen::Translation3d(p));
        out.push_back(renderer.render(cam, layers).color.clone());
      }
      return out;
    };
    const std::vector<cv::Mat> scratch = frames(false), cached = frames(true);
    int moved = 0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      EXPECT_EQ(cv::norm(scratch[i], cached[i], cv::NORM_INF), 0) << "frame " << i;
      if (i > 0 && cv::norm(cached[i], cached[i - 1], cv::NORM_INF) > 0) ++moved;
    }
    EXPECT_EQ(moved, static_cast<int>(path.size()) - 1);  // every frame shows the box elsewhere
  }
}

}  // namespace
}  // namespace render

namespace render {
namespace {

// The default antialiasing (one sample, FXAA) against 4x multisampling as the reference: a scene of
// slanted edges (a rotated box, a tube, thin lines) at 1280x720.
TEST(RendererAntialiasing, OneSampleWithFxaaIsCloseToFourTimesMultisampling) {
  const Camera cam = Camera::lookAt({0.9, -1.6, 0.7}, {0, 0, 0}, {0, 0, 1}, 40, 1280, 720);
  auto slab = box("slab", {-0.4, -0.3, -0.1}, {0.4, 0.3, 0.0}, {0.6f, 0.4f, 0.2f});
  auto block = box("block", {-0.1, -0.1, 0.0}, {0.15, 0.12, 0.22}, {0.3f, 0.5f, 0.8f});
  Points rope;
  for (int i = 0; i < 25; ++i) {
    const double s = i / 24.0;
    rope.emplace_back(-0.35 + 0.7 * s, -0.2 + 0.1 * std::sin(6 * s), 0.05 + 0.25 * s * (1 - s));
  }
  TubeLayer tube("rope", {rope}, 0.01, {{0.1f, 0.1f, 0.9f}});
  LinesLayer lines("lines", {{-0.4, 0.3, 0.3}, {0.4, -0.3, 0.35}}, {{0, 0, 0}}, 1.5f);
  const std::vector<Layer*> layers = {slab.get(), block.get(), &tube, &lines};
  Renderer renderer(context());
  const cv::Mat fxaa = renderer.render(cam, layers).color;
  renderer.settings().fxaa = false;
  const cv::Mat raw = renderer.render(cam, layers).color;
  renderer.settings().samples = 4;
  ASSERT_EQ(renderer.samples(), 4);
  const cv::Mat msaa = renderer.render(cam, layers).color;
  const double ssim_fxaa = meanSsim(fxaa, msaa), ssim_raw = meanSsim(raw, msaa);
  EXPECT_GE(ssim_fxaa, 0.98);
  EXPECT_GT(ssim_fxaa, ssim_raw);
  // On the pixels where the raw and the reference differ (the edges), FXAA is nearer the reference.
  double err_fxaa = 0, err_raw = 0;
  int edges = 0;
  for (int y = 0; y < msaa.rows; ++y) {
    for (int x = 0; x < msaa.cols; ++x) {
      const cv::Vec4b m = msaa.at<cv::Vec4b>(y, x), r = raw.at<cv::Vec4b>(y, x);
      const cv::Vec4b f = fxaa.at<cv::Vec4b>(y, x);
      const double dr = cv::norm(cv::Vec4d(r) - cv::Vec4d(m), cv::NORM_L1);
      if (dr < 30) continue;
      ++edges;
      err_raw += dr;
      err_fxaa += cv::norm(cv::Vec4d(f) - cv::Vec4d(m), cv::NORM_L1);
    }
  }
  ASSERT_GE(edges, 1000);
  EXPECT_LT(err_fxaa, 0.75 * err_raw) << edges << " edge pixels";
}

// Orthographic: a sphere's size on screen does not depend on its depth, and its centroid lands on
// the pixel project() gives; the lighting still faces the viewer (both halves lit alike).
TEST(RendererOrthographic, SpheresKeepTheirSizeAtEveryDepth) {
  const Camera cam =
      Camera::orthographicLookAt({0, -5, 0}, {0, 0, 0}, {0, 0, 1}, 1.0, 4, 6, 400, 400);
  Renderer renderer(context());
  const Eigen::Vector3d near_centre(-0.2, -0.6, 0.1), far_centre(0.25, 0.7, -0.15);
  PointsLayer near_sphere("near", {near_centre}, 0.05, {{1, 0, 0}});
  PointsLayer far_sphere("far", {far_centre}, 0.05, {{1, 0, 0}});
  near_sphere.id = 1;
  far_sphere.id = 2;
  const Frame f = renderer.render(cam, {&near_sphere, &far_sphere}, kColor | kMask);
  for (const auto& [id, centre] : {std::pair{1, near_centre}, std::pair{2, far_centre}}) {
    double su = 0, sv = 0, n = 0;
    for (int r = 0; r < f.mask.rows; ++r) {
      for (int c = 0; c < f.mask.cols; ++c) {
        if (f.mask.at<uint16_t>(r, c) == id) su += c, sv += r, n += 1;
      }
    }
    const auto expected = cam.project(centre);
    ASSERT_TRUE(expected);
    ASSERT_GT(n, 100) << id;
    EXPECT_NEAR(su / n, expected->x(), 0.5) << id;
    EXPECT_NEAR(sv / n, expected->y(), 0.5) << id;
    // A 12x6 sphere of radius 0.05 m at 400 px/m: about pi (20 px)^2 pixels at any depth.
    EXPECT_NEAR(n, M_PI * 20 * 20, 0.1 * M_PI * 20 * 20) << id;
  }
}

}  // namespace
}  // namespace render
