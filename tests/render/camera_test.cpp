// Camera math without GL: OpenCV axes, projection, orbit, scaling.
#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace render {
namespace {

TEST(Camera, LookAtGivesOpenCvAxes) {
  // Eye on -y looking at the origin along +y, z up: image x is world +x, image y (down) is world
  // -z.
  const Camera cam = Camera::lookAt({0, -2, 0}, {0, 0, 0}, {0, 0, 1}, 60, 640, 480);
  const Eigen::Matrix3d R_WC = cam.X_WC().linear();
  EXPECT_TRUE(R_WC.col(0).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE(R_WC.col(1).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_TRUE(R_WC.col(2).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(cam.eye().isApprox(Eigen::Vector3d(0, -2, 0), 1e-12));
  const double f = 240 / std::tan(M_PI / 6);
  EXPECT_NEAR(cam.K()(0, 0), f, 1e-9);
  EXPECT_NEAR(cam.K()(1, 1), f, 1e-9);
  EXPECT_NEAR(cam.K()(0, 2), 319.5, 1e-12);
  EXPECT_NEAR(cam.K()(1, 2), 239.5, 1e-12);
}

TEST(Camera, ProjectsKnownPoints) {
  const Camera cam = Camera::lookAt({0, -2, 0}, {0, 0, 0}, {0, 0, 1}, 60, 640, 480);
  const double f = cam.K()(0, 0);
  // The target is at the principal point.
  const auto c = cam.project({0, 0, 0});
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->x(), 319.5, 1e-9);
  EXPECT_NEAR(c->y(), 239.5, 1e-9);
  // 0.1 m right and 0.2 m up at 2 m depth.
  const auto p = cam.project({0.1, 0, 0.2});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 319.5 + f * 0.1 / 2, 1e-9);
  EXPECT_NEAR(p->y(), 239.5 - f * 0.2 / 2, 1e-9);
  // Behind the camera: nothing.
  EXPECT_FALSE(cam.project({0, -3, 0}));
}

TEST(Camera, GlProjectionAgreesWithProject) {
  Eigen::Matrix3d K;
  K << 500, 0, 300.25, 0, 520, 210.75, 0, 0, 1;  // off-centre principal point, non-square pixels
  const Camera ref = Camera::lookAt({0.3, -1.5, 0.7}, {0.1, 0.2, 0.1}, {0, 0, 1}, 50, 640, 480);
  const Camera cam(640, 480, K, ref.X_CW(), 0.01, 50);
  const Eigen::Vector3d p_W(0.25, 0.1, 0.3);
  const Eigen::Vector4d clip =
      (cam.projectionMatrix() * cam.viewMatrix()).cast<double>() * p_W.homogeneous();
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  // Window coordinates (image row v is GL row v: the renderer reads rows back top-down), converted
  // to OpenCV pixel centres.
  const double u = (ndc.x() + 1) / 2 * 640 - 0.5;
  const double v = (ndc.y() + 1) / 2 * 480 - 0.5;
  const auto expected = cam.project(p_W);
  ASSERT_TRUE(expected);
  EXPECT_NEAR(u, expected->x(), 1e-3);  // float matrices: ~1e-7 relative of a few hundred px
  EXPECT_NEAR(v, expected->y(), 1e-3);
  EXPECT_GT(ndc.z(), -1);
  EXPECT_LT(ndc.z(), 1);
}

TEST(Camera, OrbitRoundTrip) {
  const Eigen::Vector3d target(0.1, 0.9, 0.2);
  const Camera cam = Camera::orbit(target, 0.7, 0.4, 1.6, {0, 0, 1}, 45, 320, 240);
  EXPECT_NEAR((cam.eye() - target).norm(), 1.6, 1e-12);
  const Eigen::Vector3d aed = Camera::orbitParameters(cam.eye(), target, {0, 0, 1});
  EXPECT_NEAR(aed[0], 0.7, 1e-12);
  EXPECT_NEAR(aed[1], 0.4, 1e-12);
  EXPECT_NEAR(aed[2], 1.6, 1e-12);
  // Azimuth 0, elevation 0 puts the eye on +x of the target.
  const Camera x = Camera::orbit(target, 0, 0, 2, {0, 0, 1}, 45, 320, 240);
  EXPECT_TRUE(x.eye().isApprox(target + Eigen::Vector3d(2, 0, 0), 1e-12));
  // The target projects to the image centre.
  const auto c = cam.project(target);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->x(), 159.5, 1e-9);
  EXPECT_NEAR(c->y(), 119.5, 1e-9);
}

TEST(Camera, ScaledKeepsTheViewOfAPoint) {
  const Camera cam = Camera::lookAt({0.5, -1.2, 0.8}, {0, 0.3, 0}, {0, 0, 1}, 40, 640, 360);
  const Camera big = cam.scaled(2.0);
  EXPECT_EQ(big.width(), 1280);
  EXPECT_EQ(big.height(), 720);
  const Eigen::Vector3d p(0.2, 0.1, 0.15);
  const Eigen::Vector2d a = *cam.project(p), b = *big.project(p);
  // Continuous image coordinates (u + 0.5) scale by exactly 2.
  EXPECT_NEAR(b.x() + 0.5, 2 * (a.x() + 0.5), 1e-9);
  EXPECT_NEAR(b.y() + 0.5, 2 * (a.y() + 0.5), 1e-9);
}

TEST(Camera, RejectsDegenerateInput) {
  EXPECT_THROW(Camera::lookAt({0, 0, 1}, {0, 0, 0}, {0, 0, 1}, 45, 64, 64), std::invalid_argument);
  EXPECT_THROW(Camera::lookAt({0, 0, 0}, {0, 0, 0}, {0, 0, 1}, 45, 64, 64), std::invalid_argument);
  EXPECT_THROW(Camera::lookAt({1, 0, 0}, {0, 0, 0}, {0, 0, 1}, 0, 64, 64), std::invalid_argument);
  EXPECT_THROW(Camera::lookAt({1, 0, 0}, {0, 0, 0}, {0, 0, 1}, 45, 0, 64), std::invalid_argument);
}

TEST(Camera, ExportHoldsIntrinsicsAndExtrinsics) {
  const Camera cam = Camera::lookAt({0, -2, 0}, {0, 0, 0}, {0, 0, 1}, 60, 640, 480);
  const CameraExport e = exportCamera(cam);
  EXPECT_EQ(e.width, 640);
  EXPECT_EQ(e.height, 480);
  EXPECT_TRUE(e.K.isApprox(cam.K()));
  // X_CW maps the eye to the camera origin.
  EXPECT_NEAR((e.X_CW * Eigen::Vector4d(0, -2, 0, 1)).head<3>().norm(), 0, 1e-12);
}

TEST(Camera, OrthographicKeepsSizeAtEveryDepthAndAgreesWithItsGlProjection) {
  // Looking down at the origin from 10 m: 0.5 m over 400 rows is 800 pixels per metre.
  const Camera cam =
      Camera::orthographicLookAt({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 0.5, 9.5, 11, 600, 400);
  EXPECT_TRUE(cam.orthographic());
  EXPECT_DOUBLE_EQ(cam.pixelsPerMetre(3), 800);
  EXPECT_DOUBLE_EQ(cam.pixelsPerMetre(30), 800);
  const auto centre = cam.project({0, 0, 0});
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 299.5, 1e-9);
  EXPECT_NEAR(centre->y(), 199.5, 1e-9);
  // World +y is up in the image, +x to the right; the height does not move a point.
  for (const double z : {-0.4, 0.0, 0.4}) {
    const auto p = cam.project({0.1, 0.05, z});
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->x(), 299.5 + 80, 1e-9) << z;
    EXPECT_NEAR(p->y(), 199.5 - 40, 1e-9) << z;
    const Eigen::Vector4d clip = (cam.projectionMatrix() * cam.viewMatrix()).cast<double>() *
                                 Eigen::Vector4d(0.1, 0.05, z, 1);
    const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
    EXPECT_NEAR((ndc.x() + 1) / 2 * 600 - 0.5, p->x(), 1e-3) << z;
    EXPECT_NEAR((ndc.y() + 1) / 2 * 400 - 0.5, p->y(), 1e-3) << z;
    // Depth is linear between the near plane (10 - 9.5 = z 0.5) and the far one (z -1).
    EXPECT_NEAR(ndc.z(), 2 * (10 - z - 9.5) / (11 - 9.5) - 1, 1e-5) << z;
  }
  EXPECT_FALSE(cam.project({0, 0, 0.6}));  // in front of the near plane
  const Camera big = cam.scaled(2);
  EXPECT_TRUE(big.orthographic());
  EXPECT_DOUBLE_EQ(big.pixelsPerMetre(1), 1600);
}

}  // namespace
}  // namespace render
