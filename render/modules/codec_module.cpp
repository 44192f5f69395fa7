// libaugscope_codecs.so: OpenCV's image codecs (render/codec_module.h).
#include <opencv2/imgcodecs.hpp>
#include <type_traits>

#include "render/codec_module.h"

extern "C" bool augscope_encode_image(const std::string& extension, const cv::Mat& image,
                                      std::vector<unsigned char>& bytes) {
  static_assert(std::is_same_v<decltype(augscope_encode_image), render::EncodeImage>);
  return cv::imencode(extension, image, bytes);
}

extern "C" cv::Mat augscope_decode_image(const std::vector<unsigned char>& bytes) {
  static_assert(std::is_same_v<decltype(augscope_decode_image), render::DecodeImage>);
  return cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
}
