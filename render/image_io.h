// Writers for renders that serve as figures and as ground truth. Every file goes through a
// temporary name in the same folder followed by a rename, so a reader never sees half a file and a
// failed run leaves nothing behind. Provenance (program version, scene, example, seed, step...) is
// a map of key -> value stored as PNG tEXt chunks (inserted before IEND; Latin-1 keywords of 1-79
// characters) or, for formats without text chunks, as a sidecar "<file>.json". Failures to write
// (missing folder, no permission) throw core::InputError naming the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/camera.h"

namespace render {

using Provenance = std::map<std::string, std::string>;

// A temporary name beside path, keeping the extension (encoders pick the format by it), for
// writing a file that a rename then puts into place.
std::filesystem::path temporaryPathFor(const std::filesystem::path& path);

// Writes bytes to path via a temporary file and rename.
void writeFileAtomic(const std::filesystem::path& path, const std::vector<unsigned char>& bytes);

// PNG of an 8-bit BGR/BGRA/grey or 16-bit image, with provenance as tEXt chunks.
void writePng(const std::filesystem::path& path, const cv::Mat& image,
              const Provenance& provenance = {});
// Inserts tEXt chunks before the IEND chunk of an encoded PNG. Throws std::invalid_argument for a
// byte stream that is not a PNG or for keywords that PNG does not allow.
std::vector<unsigned char> addPngText(const std::vector<unsigned char>& png,
                                      const Provenance& provenance);
// The tEXt chunks of a PNG file (CRCs checked). Throws core::InputError for unreadable files,
// non-PNGs and bad CRCs.
Provenance readPngText(const std::filesystem::path& path);
// CRC-32 as PNG and zlib define it (polynomial 0xEDB88320, init and final xor 0xFFFFFFFF).
std::uint32_t crc32(const unsigned char* data, std::size_t size, std::uint32_t crc = 0);

// Metric depth (CV_32F metres, 0 = nothing) as a 32-bit float TIFF.
void writeDepthTiff(const std::filesystem::path& path, const cv::Mat& depth);
// Depth as a 16-bit PNG in millimetres (rounded, saturated at 65535; 0 = nothing).
void writeDepthPngMillimetres(const std::filesystem::path& path, const cv::Mat& depth,
                              const Provenance& provenance = {});
// Object ids (CV_16U) as a 16-bit grey PNG.
void writeMaskPng(const std::filesystem::path& path, const cv::Mat& mask,
                  const Provenance& provenance = {});
// "<path>.json" holding the provenance map.
void writeProvenanceSidecar(const std::filesystem::path& path, const Provenance& provenance);
// Camera JSON: {"width", "height", "K" (3x3 row-major), "X_CW" (4x4 row-major, world -> camera,
// OpenCV axes: x right, y down, z forward), "near", "far", "projection" ("pinhole", or
// "orthographic": K without the division by z), "convention"}.
void writeCameraJson(const std::filesystem::path& path, const Camera& camera,
                     const Provenance& provenance = {});

}  // namespace render
