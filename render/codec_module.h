// The codec module's interface (render/modules/codec_module.cpp, libaugscope_codecs.so):
// OpenCV's imgcodecs for the formats other than PNG (png_codec.h): the depth TIFF that `render`
// writes, and the JPEG, TIFF and BMP files that `compare` reads. Both may throw cv::Exception.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace render {

// cv::imencode: false when OpenCV cannot encode `image` as `extension` (".tiff").
using EncodeImage = bool(const std::string& extension, const cv::Mat& image,
                         std::vector<unsigned char>& bytes);
// cv::imdecode with IMREAD_UNCHANGED: empty when OpenCV cannot decode the bytes.
using DecodeImage = cv::Mat(const std::vector<unsigned char>& bytes);

inline constexpr const char* kCodecModule = "augscope_codecs";
inline constexpr const char* kEncodeImage = "augscope_encode_image";
inline constexpr const char* kDecodeImage = "augscope_decode_image";

}  // namespace render
