// What makes a figure readable without guessing: the arrow-scale legend (viz/arrow_scale_legend.h)
// says what a length means, in numbers computed here from the camera independently, and the
// orthographic inset (viz/inset_view.h) picks its view from the contacts and frames the rope.
// No GL: the legend and the inset's camera are plain numbers.
#include <gtest/gtest.h>

#include "augment/sdf.h"
#include "common/primitive_meshes.h"
#include "core/input_error.h"
#include "viz/arrow_scale_legend.h"
#include "viz/inset_view.h"
#include "viz/view_settings.h"

namespace {

using viz::Arrow;
using viz::ArrowGroup;

TEST(ArrowScaleLegend, ABarIsItsRoundLengthAtTheArrowsDepthAndSaysWhatItStandsFor) {
  // Camera 2 m from the arrows, looking along +y: fy / 2 pixels per metre there.
  const render::Camera camera =
      render::Camera::lookAt({0, -2, 0}, {0, 0, 0}, {0, 0, 1}, 45, 1280, 720);
  std::vector<Arrow> arrows;
  arrows.push_back({{0, 0, 0}, {0.3, 0, 0}, ArrowGroup::kOccupancy, viz::kPointArrows, {}, 0});
  arrows.push_back({{0.1, 0, 0}, {0, 0, 0.1}, ArrowGroup::kTotal, viz::kRigidArrows, {}, 1});
  arrows.push_back({{0.2, 0, 0}, {0.01, 0, 0}, ArrowGroup::kRobot, viz::kPointArrows, {}, 2});
  const viz::ArrowScales scales = {0.4, 2.0};  // metres per unit
  // An arrow length of 0.25 m: the bar is the round length below its half, 0.1 m.
  const std::vector<render::ScaleBar> bars = viz::arrowScaleBars(arrows, scales, camera, 0.25);
  ASSERT_EQ(bars.size(), 3u);
  const double pixels = 0.1 * camera.K()(1, 1) / 2.0;
  for (const render::ScaleBar& b : bars) EXPECT_EQ(b.pixels, std::lround(pixels)) << b.label;
  EXPECT_EQ(bars[0].label, "10 cm = 0.25 cost/m");          // 0.1 / 0.4
  EXPECT_EQ(bars[1].label, "10 cm = 0.05 cost/m (rigid)");  // 0.1 / 2
  EXPECT_EQ(bars[2].label, "10 cm = 0.25 m IK error");      // the robot's arrows are metres
  EXPECT_TRUE(viz::arrowScaleBars({}, scales, camera, 0.25).empty());
  EXPECT_EQ(viz::arrowScaleBars(arrows, scales, camera, 0.12).front().label,
            "5 cm = 0.125 cost/m");  // the default arrow length's bar
  EXPECT_EQ(viz::lengthText(0.05), "5 cm");
  EXPECT_EQ(viz::lengthText(0.002), "2 mm");
  EXPECT_EQ(viz::lengthText(2), "2 m");
}

TEST(ArrowScaleOption, AbsoluteFixesBothKindsAndBadValuesAreOneLine) {
  viz::ViewSettings o;
  o.arrow_scale = "absolute:0.5";
  const viz::ViewOptions v = viz::viewOptions(o);
  EXPECT_EQ(v.arrow_scales[0], 0.5);
  EXPECT_EQ(v.arrow_scales[1], 0.5);
  o.arrow_scale = "auto";
  EXPECT_EQ(viz::viewOptions(o).arrow_scales[0], 0);  // 0: from the longest arrow
  for (const char* bad :
       {"absolute:", "absolute:-1", "absolute:nan", "absolute:0.5x", "0.5", "absolute:inf"}) {
    o.arrow_scale = bad;
    try {
      viz::viewOptions(o);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("--arrow-scale is '" + std::string(bad) + "'"), std::string::npos)
          << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

class InsetView : public ::testing::Test {
 protected:
  // A 0.4 m cube whose top is at z = 0.2, and the SDF around it.
  void SetUp() override {
    box_ = testing_common::boxMesh({-0.2, 0.6, -0.2}, {0.2, 1.0, 0.2});
    augment::SdfSettings settings;
    settings.resolution = 0.01;
    settings.min = {-0.5, 0.3, -0.5};
    settings.max = {0.5, 1.3, 0.5};
    sdf_ = augment::buildSdf({&box_}, settings);
  }
  viz::InsetCamera inset(viz::InsetView view, const std::vector<Eigen::Vector3d>& rope) const {
    return viz::insetCamera(view, {rope}, sdf_, kThreshold, main_, 640, 360);
  }
  // A rope of 25 points from a to b.
  static std::vector<Eigen::Vector3d> line(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    std::vector<Eigen::Vector3d> out;
    for (int i = 0; i < 25; ++i) out.push_back(a + (b - a) * (i / 24.0));
    return out;
  }
  static constexpr double kThreshold = 0.015;
  augment::TriangleMesh box_;
  augment::SignedDistanceField sdf_;
  const render::Camera main_ =
      render::Camera::lookAt({0.6, -0.4, 0.8}, {0, 0.8, 0}, {0, 0, 1}, 45, 1280, 720);
};

TEST_F(InsetView, AutoLooksAcrossTheDominantContactNormal) {
  // On the top face (1 cm above it): seen from the side, across the rope's length (x).
  const viz::InsetCamera on_top =
      inset(viz::InsetView::kAuto, line({-0.15, 0.8, 0.21}, {0.15, 0.8, 0.21}));
  EXPECT_EQ(on_top.label, "side, orthographic: 25 on faces");
  const Eigen::Vector3d look_top = on_top.camera.X_WC().linear().col(2);
  EXPECT_NEAR(look_top.z(), 0, 1e-9);  // horizontal
  EXPECT_NEAR(look_top.x(), 0, 1e-9);  // perpendicular to the rope (along x)
  EXPECT_GT(look_top.y(), 0);          // from the main camera's side (it looks along +y)
  // Against the +x wall, hanging down it: seen from above.
  const viz::InsetCamera on_wall =
      inset(viz::InsetView::kAuto, line({0.21, 0.8, 0.15}, {0.21, 0.8, -0.15}));
  EXPECT_EQ(on_wall.label, "top, orthographic: 25 on walls");
  EXPECT_NEAR(on_wall.camera.X_WC().linear().col(2).z(), -1, 1e-9);
  // Touching nothing: from above.
  const viz::InsetCamera apart =
      inset(viz::InsetView::kAuto, line({-0.15, 0.8, 0.35}, {0.15, 0.8, 0.35}));
  EXPECT_EQ(apart.label, "top, orthographic: no contact");
}

TEST_F(InsetView, EveryViewFramesTheRopeAndCutsAwayOnlyWhatIsInFrontOfIt) {
  const std::vector<Eigen::Vector3d> rope = line({-0.15, 0.7, 0.21}, {0.12, 0.9, 0.3});
  for (const viz::InsetView view :
       {viz::InsetView::kTop, viz::InsetView::kSide, viz::InsetView::kFront}) {
    const render::Camera c = inset(view, rope).camera;
    EXPECT_TRUE(c.orthographic());
    double min_u = 1e9, max_u = -1e9, min_v = 1e9, max_v = -1e9;
    for (const Eigen::Vector3d& p : rope) {
      const auto uv = c.project(p);
      ASSERT_TRUE(uv) << "a rope point is in front of the near plane";
      min_u = std::min(min_u, uv->x());
      max_u = std::max(max_u, uv->x());
      min_v = std::min(min_v, uv->y());
      max_v = std::max(max_v, uv->y());
      const double z = (c.X_CW() * p).z();
      EXPECT_GT(z, c.near() + 0.049);  // 5 cm in front of the rope stay in the section
      EXPECT_LT(z, c.far());
    }
    EXPECT_GE(min_u, 0);
    EXPECT_LE(max_u, c.width() - 1);
    EXPECT_GE(min_v, 0);
    EXPECT_LE(max_v, c.height() - 1);
    // ... and fills a good part of it (the margin is 30 % plus 4 cm).
    EXPECT_GT(std::max((max_u - min_u) / c.width(), (max_v - min_v) / c.height()), 0.4);
  }
  EXPECT_THROW(viz::parseInsetView("diagonal"), core::InputError);
  EXPECT_EQ(viz::parseInsetView("off"), viz::InsetView::kOff);
}

}  // namespace
