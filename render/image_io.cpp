#include "render/image_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "core/input_error.h"
#include "core/module_loader.h"
#include "render/codec_module.h"
#include "render/png_codec.h"

namespace render {
namespace fs = std::filesystem;

fs::path temporaryPathFor(const fs::path& path) {
  fs::path t = path;
  t.replace_filename("." + path.stem().string() + ".tmp" + std::to_string(getpid()) +
                     path.extension().string());
  return t;
}

namespace {

constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::uint32_t readBe32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

void appendBe32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<unsigned char>(v >> shift));
}

// PNG through libpng; other formats through OpenCV's codecs in the codec module.
std::vector<unsigned char> encode(const fs::path& path, const std::string& ext, const cv::Mat& m) {
  std::vector<unsigned char> bytes;
  bool ok = false;
  try {
    if (ext == ".png") return encodePng(m);
    ok = core::moduleFunction<EncodeImage>(kCodecModule, kEncodeImage)(ext, m, bytes);
  } catch (const cv::Exception& e) {
    throw core::InputError(path, std::string("cannot encode image: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw core::InputError(path, std::string("cannot encode image: ") + e.what());
  }
  if (!ok) throw core::InputError(path, "cannot encode image as " + ext);
  return bytes;
}

void writeJsonAtomic(const fs::path& path, const nlohmann::json& j) {
  const std::string text = j.dump(2) + "\n";
  writeFileAtomic(path, std::vector<unsigned char>(text.begin(), text.end()));
}

void requireType(const fs::path& path, const cv::Mat& m, int type, const char* what) {
  if (m.empty() || m.type() != type) {
    throw std::invalid_argument(path.filename().string() + ": " + what +
                                " image has the wrong type");
  }
}

}  // namespace

std::uint32_t crc32(const unsigned char* data, std::size_t size, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  crc ^= 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xff] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

void writeFileAtomic(const fs::path& path, const std::vector<unsigned char>& bytes) {
  const fs::path temp = temporaryPathFor(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw core::InputError(
        path, "cannot open for writing (" + temp.string() + "): " + std::strerror(errno));
  }
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    ::unlink(temp.c_str());
    throw core::InputError(path, std::string(what) + ": " + reason);
  };
  for (std::size_t written = 0; written < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("write failed");
    written += static_cast<std::size_t>(n);
  }
  // fsync so a crash after the rename cannot leave an empty file under the final name.
  if (::fsync(fd) != 0) fail("write failed");
  if (::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temp.c_str());
    throw core::InputError(path, "write failed: " + reason);
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw core::InputError(path, "cannot rename temporary file into place: " + ec.message());
  }
}

std::vector<unsigned char> addPngText(const std::vector<unsigned char>& png,
                                      const Provenance& provenance) {
  if (png.size() < 8 + 12 || !std::equal(kPngSignature, kPngSignature + 8, png.begin())) {
    throw std::invalid_argument("addPngText: not a PNG byte stream");
  }
  // Walk the chunks to the IEND chunk.
  std::size_t pos = 8, iend = 0;
  while (pos + 12 <= png.size()) {
    const std::uint32_t length = readBe32(&png[pos]);
    if (std::equal(png.begin() + pos + 4, png.begin() + pos + 8, "IEND")) {
      iend = pos;
      break;
    }
    pos += 12 + std::size_t(length);
  }
  if (iend == 0) throw std::invalid_argument("addPngText: PNG has no IEND chunk");

  std::vector<unsigned char> out(png.begin(), png.begin() + iend);
  for (const auto& [key, value] : provenance) {
    if (key.empty() || key.size() > 79 || key.front() == ' ' || key.back() == ' ' ||
        key.find('\0') != std::string::npos) {
      throw std::invalid_argument("addPngText: keyword \"" + key + "\" is not 1-79 characters");
    }
    if (value.find('\0') != std::string::npos) {
      throw std::invalid_argument("addPngText: value of \"" + key + "\" contains a NUL");
    }
    std::vector<unsigned char> chunk = {'t', 'E', 'X', 't'};
    chunk.insert(chunk.end(), key.begin(), key.end());
    chunk.push_back(0);
    chunk.insert(chunk.end(), value.begin(), value.end());
    appendBe32(out, static_cast<std::uint32_t>(chunk.size() - 4));
    out.insert(out.end(), chunk.begin(), chunk.end());
    appendBe32(out, crc32(chunk.data(), chunk.size()));
  }
  out.insert(out.end(), png.begin() + iend, png.end());
  return out;
}

Provenance readPngText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path, "cannot open");
  const std::vector<unsigned char> png((std::istreambuf_iterator<char>(in)),
                                       std::istreambuf_iterator<char>());
  if (png.size() < 8 || !std::equal(kPngSignature, kPngSignature + 8, png.begin())) {
    throw core::InputError(path, "not a PNG file");
  }
  Provenance text;
  std::size_t pos = 8;
  while (pos + 12 <= png.size()) {
    const std::uint32_t length = readBe32(&png[pos]);
    if (pos + 12 + std::size_t(length) > png.size()) {
      throw core::InputError(path, "truncated chunk at byte " + std::to_string(pos));
    }
    const unsigned char* type = &png[pos + 4];
    const std::uint32_t stored = readBe32(&png[pos + 8 + length]);
    if (crc32(type, 4 + std::size_t(length)) != stored) {
      throw core::InputError(path, "bad CRC in chunk at byte " + std::to_string(pos));
    }
    if (std::equal(type, type + 4, "tEXt")) {
      const char* data = reinterpret_cast<const char*>(type + 4);
      const std::string chunk(data, length);
      const std::size_t nul = chunk.find('\0');
      if (nul != std::string::npos) text[chunk.substr(0, nul)] = chunk.substr(nul + 1);
    }
    if (std::equal(type, type + 4, "IEND")) break;
    pos += 12 + std::size_t(length);
  }
  return text;
}

void writePng(const fs::path& path, const cv::Mat& image, const Provenance& provenance) {
  if (image.empty()) throw std::invalid_argument(path.filename().string() + ": empty image");
  writeFileAtomic(path, addPngText(encode(path, ".png", image), provenance));
}

void writeDepthTiff(const fs::path& path, const cv::Mat& depth) {
  requireType(path, depth, CV_32FC1, "depth");
  writeFileAtomic(path, encode(path, ".tiff", depth));
}

void writeDepthPngMillimetres(const fs::path& path, const cv::Mat& depth,
                              const Provenance& provenance) {
  requireType(path, depth, CV_32FC1, "depth");
  cv::Mat mm;
  depth.convertTo(mm, CV_16U, 1000.0);  // rounds and saturates
  writePng(path, mm, provenance);
}

void writeMaskPng(const fs::path& path, const cv::Mat& mask, const Provenance& provenance) {
  requireType(path, mask, CV_16UC1, "mask");
  writePng(path, mask, provenance);
}

void writeProvenanceSidecar(const fs::path& path, const Provenance& provenance) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : provenance) j[k] = v;
  fs::path sidecar = path;
  sidecar += ".json";
  writeJsonAtomic(sidecar, j);
}

void writeCameraJson(const fs::path& path, const Camera& camera, const Provenance& provenance) {
  const CameraExport e = exportCamera(camera);
  nlohmann::json j;
  j["width"] = e.width;
  j["height"] = e.height;
  j["K"] = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) j["K"].push_back({e.K(r, 0), e.K(r, 1), e.K(r, 2)});
  j["X_CW"] = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    j["X_CW"].push_back({e.X_CW(r, 0), e.X_CW(r, 1), e.X_CW(r, 2), e.X_CW(r, 3)});
  j["near"] = e.near;
  j["far"] = e.far;
  j["projection"] = camera.orthographic() ? "orthographic" : "pinhole";
  j["convention"] = std::string(camera.orthographic()
                                    ? "orthographic: (u, v) = (fx x + cx, fy y + cy), no division "
                                      "by z; "
                                    : "OpenCV pinhole: (u, v) = (fx x/z + cx, fy y/z + cy); ") +
                    "x right, y down, z forward; pixel (0,0) is the centre of the top-left pixel; "
                    "p_C = X_CW p_W; matrices row-major; metres";
  if (!provenance.empty()) {
    for (const auto& [k, v] : provenance) j["provenance"][k] = v;
  }
  writeJsonAtomic(path, j);
}

}  // namespace render
