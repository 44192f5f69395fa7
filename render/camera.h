// Camera: a pinhole camera with OpenCV conventions. The camera frame C has x right, y down and z
// forward (out of the lens); pixel (u, v) = (fx x/z + cx, fy y/z + cy) with (0, 0) the centre of
// the top-left pixel and v growing downwards, so K = [fx 0 cx; 0 fy cy; 0 0 1]. X_CW maps world
// points into the camera frame (p_C = X_CW p_W). The GL projection is derived from exactly these
// numbers, so a rendered point lands on the pixel project() returns.
// An orthographic camera keeps the same frame and K but drops the division by z: pixel (u, v) =
// (fx x + cx, fy y + cy), fx = fy pixels per metre at every depth.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace render {

class Camera {
 public:
  Camera() = default;
  Camera(int width, int height, const Eigen::Matrix3d& K, const Eigen::Isometry3d& X_CW,
         double near = 0.01, double far = 100.0);

  // Looks from eye at target; up is the world direction that appears upwards in the image (it must
  // not be parallel to target - eye). fov_y_deg is the full vertical field of view; square pixels
  // and the principal point at the image centre ((w-1)/2, (h-1)/2).
  static Camera lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up, double fov_y_deg, int width, int height);
  // Orbit about target: the eye sits at distance from target, at azimuth (radians, about up,
  // measured from the world x axis towards y for up = z) and elevation (radians above the plane
  // normal to up). up must be a world axis direction; for other ups the reference direction is the
  // world x axis projected onto the plane normal to up.
  static Camera orbit(const Eigen::Vector3d& target, double azimuth, double elevation,
                      double distance, const Eigen::Vector3d& up, double fov_y_deg, int width,
                      int height);
  // Orthographic: looks from eye at target (as lookAt) and shows view_height metres over the
  // image's height at every depth, between the planes near and far metres in front of the eye.
  static Camera orthographicLookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                   const Eigen::Vector3d& up, double view_height, double near,
                                   double far, int width, int height);
  // The azimuth/elevation/distance of eye about target (inverse of orbit()).
  static Eigen::Vector3d orbitParameters(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                         const Eigen::Vector3d& up);

  // The same view at a different resolution (print scale): width, height and K scaled by s.
  Camera scaled(double s) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Matrix3d& K() const { return K_; }
  const Eigen::Isometry3d& X_CW() const { return X_CW_; }
  Eigen::Isometry3d X_WC() const { return X_CW_.inverse(); }
  Eigen::Vector3d eye() const { return X_WC().translation(); }
  double near() const { return near_; }
  double far() const { return far_; }
  bool orthographic() const { return orthographic_; }

  // Pixel of a world point, or nothing if the point is not in front of the camera (z <= near).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_W) const;
  // Pixel units per metre at camera-frame depth z (fy / z): a sphere of radius r at depth z spans
  // about r * fy / z pixels.
  // (Orthographic: fy at every depth.)
  double pixelsPerMetre(double z) const { return orthographic_ ? K_(1, 1) : K_(1, 1) / z; }

  // GL matrices (column-major floats ready for glUniformMatrix4fv). view = X_CW (the camera frame
  // stays OpenCV's); projection maps that frame to GL clip space such that image row v lands in GL
  // framebuffer row v: glReadPixels (which starts at GL row 0) then yields top-down rows with no
  // flip. The image is therefore upside down in GL's own terms, which nothing else observes.
  Eigen::Matrix4f viewMatrix() const { return X_CW_.matrix().cast<float>(); }
  Eigen::Matrix4f projectionMatrix() const;

 private:
  int width_ = 640, height_ = 480;
  Eigen::Matrix3d K_ = Eigen::Matrix3d::Identity();
  Eigen::Isometry3d X_CW_ = Eigen::Isometry3d::Identity();
  double near_ = 0.01, far_ = 100.0;
  bool orthographic_ = false;
};

// The numbers a camera JSON holds, so renders can serve as ground truth. Writing them is the
// caller's business (see writeCameraJson in image_io.h).
struct CameraExport {
  int width = 0, height = 0;
  Eigen::Matrix3d K;     // intrinsics, pixels
  Eigen::Matrix4d X_CW;  // extrinsics, world -> camera (OpenCV frame), metres
  double near = 0, far = 0;
};
CameraExport exportCamera(const Camera& camera);

}  // namespace render
