// PNG encoding and decoding with libpng, in OpenCV's channel order (BGR, BGRA). Encoding is fast
// as OpenCV's PNG writer is (zlib level 1 with run-length matching), with one fixed row filter.
// libpng directly instead of OpenCV's imgcodecs: that library links GDAL, GDCM and OpenEXR, which
// every process would load (core/module_loader.h); the other formats are in the codec module.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace render {

// 8-bit grey, BGR or BGRA, or 16-bit grey. Throws std::invalid_argument for other types.
std::vector<unsigned char> encodePng(const cv::Mat& image);

// As cv::imdecode with IMREAD_UNCHANGED: 1, 3 or 4 channels (4 when the file has alpha, or a
// transparent colour in a colour or palette image; grey keeps one), 8 or 16 bits. An empty Mat for
// a file libpng refuses, with its reason in `error` when given.
cv::Mat decodePng(const std::vector<unsigned char>& bytes, std::string* error = nullptr);

}  // namespace render
