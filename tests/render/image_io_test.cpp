// Writers: PNG text chunks read back by parsing the file, CRC, depth and mask formats, atomic
// writes.
#include "render/image_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/run_command.h"
#include "core/input_error.h"

namespace render {
namespace {
namespace fs = std::filesystem;

// One fresh folder per process: a folder named by the pid alone could be a stale one of an earlier
// process with the same pid, still holding its files.
fs::path tempDir() {
  static const fs::path dir = testing_common::freshDir("render_io_test");
  return dir;
}

cv::Mat gradient(int w, int h) {
  cv::Mat m(h, w, CV_8UC3);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) m.at<cv::Vec3b>(r, c) = cv::Vec3b(c * 3, r * 3, (r + c) % 256);
  }
  return m;
}

int filesIn(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(ImageIo, Crc32MatchesTheStandardCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const unsigned char*>(s.data()), s.size()), 0xCBF43926u);
  const unsigned char iend[] = {'I', 'E', 'N', 'D'};
  EXPECT_EQ(crc32(iend, 4), 0xAE426082u);  // the CRC every PNG ends with
}

TEST(ImageIo, PngTextChunksRoundTrip) {
  const fs::path dir = tempDir() / "png";
  fs::create_directories(dir);
  const fs::path path = dir / "figure.png";
  const Provenance provenance = {{"Software", "augscope 0.1.0"},
                                 {"scene", "scenes/engine_bay.json"},
                                 {"seed", "42"},
                                 {"step", "17"},
                                 {"empty", ""}};
  const cv::Mat image = gradient(40, 30);
  writePng(path, image, provenance);
  EXPECT_EQ(readPngText(path), provenance);
  // The image itself is unchanged and only the final file exists (no temporary left behind).
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0);
  EXPECT_EQ(filesIn(dir), 1);
  // The file ends with IEND, the text chunks come before it.
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND");
  EXPECT_LT(bytes.find("tEXtseed"), bytes.find("IEND"));
  fs::remove_all(dir);
}

TEST(ImageIo, CorruptTextChunkIsReported) {
  const fs::path path = tempDir() / "corrupt.png";
  writePng(path, gradient(8, 8), {{"seed", "42"}});
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::size_t at = bytes.find("tEXtseed") + 9;  // inside the text
  f.seekp(static_cast<std::streamoff>(at));
  f.put('X');
  f.close();
  EXPECT_THROW(readPngText(path), core::InputError);
  EXPECT_THROW(addPngText({1, 2, 3}, {}), std::invalid_argument);
  EXPECT_THROW(addPngText(std::vector<unsigned char>(), {}), std::invalid_argument);
  std::vector<unsigned char> png;
  cv::imencode(".png", gradient(4, 4), png);
  EXPECT_THROW(addPngText(png, {{"", "x"}}), std::invalid_argument);
  EXPECT_THROW(addPngText(png, {{std::string(80, 'k'), "x"}}), std::invalid_argument);
}

TEST(ImageIo, WritingIntoAMissingFolderFailsAndWritesNothing) {
  const fs::path path = tempDir() / "no_such_folder" / "x.png";
  EXPECT_THROW(writePng(path, gradient(4, 4)), core::InputError);
  EXPECT_FALSE(fs::exists(path.parent_path()));
}

TEST(ImageIo, DepthTiffIsFloatAndPngIsMillimetres) {
  const fs::path dir = tempDir();
  cv::Mat depth(6, 5, CV_32FC1, cv::Scalar(0));
  depth.at<float>(1, 2) = 1.2346f;
  depth.at<float>(3, 4) = 0.0004f;
  depth.at<float>(5, 0) = 70.0f;  // beyond 65.535 m saturates in millimetres
  writeDepthTiff(dir / "depth.tiff", depth);
  const cv::Mat tiff = cv::imread((dir / "depth.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(tiff.type(), CV_32FC1);
  EXPECT_EQ(cv::norm(tiff, depth, cv::NORM_INF), 0);

  writeDepthPngMillimetres(dir / "depth_mm.png", depth, {{"unit", "mm"}});
  const cv::Mat mm = cv::imread((dir / "depth_mm.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1);
  EXPECT_EQ(mm.at<uint16_t>(1, 2), 1235);  // 1234.6 mm rounds to 1235
  EXPECT_EQ(mm.at<uint16_t>(3, 4), 0);
  EXPECT_EQ(mm.at<uint16_t>(5, 0), 65535);
  EXPECT_EQ(readPngText(dir / "depth_mm.png").at("unit"), "mm");

  cv::Mat mask(4, 4, CV_16UC1, cv::Scalar(0));
  mask.at<uint16_t>(2, 2) = 700;
  writeMaskPng(dir / "mask.png", mask);
  const cv::Mat m = cv::imread((dir / "mask.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.type(), CV_16UC1);
  EXPECT_EQ(m.at<uint16_t>(2, 2), 700);
  EXPECT_THROW(writeMaskPng(dir / "bad.png", depth), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

TEST(ImageIo, CameraJsonAndSidecar) {
  const fs::path dir = tempDir();
  const Camera cam = Camera::lookAt({0, -2, 0.5}, {0, 0, 0.5}, {0, 0, 1}, 60, 640, 480);
  writeCameraJson(dir / "camera.json", cam, {{"scene", "s"}});
  std::ifstream in(dir / "camera.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("width"), 640);
  EXPECT_DOUBLE_EQ(j.at("K")[0][2].get<double>(), 319.5);
  EXPECT_DOUBLE_EQ(j.at("K")[1][1].get<double>(), cam.K()(1, 1));
  // Row-major X_CW: row 2 is the forward axis (world +y) with translation -eye . forward.
  EXPECT_NEAR(j.at("X_CW")[2][1].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j.at("X_CW")[2][3].get<double>(), 2.0, 1e-12);
  EXPECT_EQ(j.at("provenance").at("scene"), "s");
  EXPECT_EQ(j.at("projection"), "pinhole");

  // An orthographic camera says so, and its K maps camera-frame points without dividing by z.
  const Camera ortho =
      Camera::orthographicLookAt({0, -2, 0.5}, {0, 0, 0.5}, {0, 0, 1}, 0.8, 0.1, 5, 640, 480);
  writeCameraJson(dir / "ortho.json", ortho);
  std::ifstream ortho_in(dir / "ortho.json");
  const nlohmann::json o = nlohmann::json::parse(ortho_in);
  EXPECT_EQ(o.at("projection"), "orthographic");
  EXPECT_NE(o.at("convention").get<std::string>().find("no division by z"), std::string::npos);
  int checked = 0;
  for (const Eigen::Vector3d& p_W :
       {Eigen::Vector3d(0.1, 0.3, 0.6), Eigen::Vector3d(-0.2, 1.5, 0.3)}) {
    Eigen::Vector4d p_C = Eigen::Vector4d::Zero();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 3; ++c) p_C[r] += o.at("X_CW")[r][c].get<double>() * p_W[c];
      p_C[r] += o.at("X_CW")[r][3].get<double>();
    }
    const double u = o.at("K")[0][0].get<double>() * p_C.x() + o.at("K")[0][2].get<double>();
    const double v = o.at("K")[1][1].get<double>() * p_C.y() + o.at("K")[1][2].get<double>();
    const std::optional<Eigen::Vector2d> px = ortho.project(p_W);
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), u, 1e-9);
    EXPECT_NEAR(px->y(), v, 1e-9);
    ++checked;
  }
  EXPECT_EQ(checked, 2);

  writeProvenanceSidecar(dir / "depth.tiff", {{"seed", "1"}});
  std::ifstream side(dir / "depth.tiff.json");
  EXPECT_EQ(nlohmann::json::parse(side).at("seed"), "1");
}

}  // namespace
}  // namespace render
