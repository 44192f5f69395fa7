// Where the rope is in an image, for tests that check pixels against geometry: the pinhole camera
// of `augscope render --camera-json` (K and X_CW, OpenCV axes), and the rope's pixels by colour
// (the rope's blues, #000099 to #5555ff lit; nothing else in a scene is blue).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>

#include "common/run_command.h"

namespace testing_common {

struct PinholeCamera {
  Eigen::Matrix3d K;
  Eigen::Matrix4d X_CW;
  int width = 0, height = 0;
  // The pixel of a world point, if it is in front of the camera and inside the image.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p_C = (X_CW * p_W.homogeneous()).head<3>();
    if (p_C.z() <= 0.01) return std::nullopt;
    const Eigen::Vector3d uv = K * (p_C / p_C.z());
    if (uv.x() < 0 || uv.y() < 0 || uv.x() > width - 1 || uv.y() > height - 1) return std::nullopt;
    return uv.head<2>();
  }
};

inline PinholeCamera readCameraJson(const std::filesystem::path& file) {
  const nlohmann::json cam = nlohmann::json::parse(slurp(file));
  PinholeCamera c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.K(i, j) = cam.at("K")[i][j];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) c.X_CW(i, j) = cam.at("X_CW")[i][j];
  c.width = cam.at("width");
  c.height = cam.at("height");
  return c;
}

inline bool ropeBlue(const cv::Vec3b& bgr) {
  return bgr[0] > bgr[2] + 60 && bgr[0] > bgr[1] + 60;
}

// The rope's pixels of a BGR image.
inline cv::Mat ropeMask(const cv::Mat& bgr) {
  cv::Mat mask(bgr.size(), CV_8U, cv::Scalar(0));
  for (int v = 0; v < bgr.rows; ++v) {
    for (int u = 0; u < bgr.cols; ++u) mask.at<uint8_t>(v, u) = ropeBlue(bgr.at<cv::Vec3b>(v, u));
  }
  return mask;
}

}  // namespace testing_common
