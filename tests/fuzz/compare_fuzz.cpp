// Fuzzes what `augscope compare` reads: readImageForCompare on an input file (PNG structure check,
// then OpenCV's decoders), then compareImages of that image with itself and with a fixed 16×16
// image (size and channel mismatches must be core::InputError). Seeds: tests/fuzz/corpus/compare/.
#include <opencv2/core.hpp>

#include "core/input_error.h"
#include "fuzz_input.h"
#include "render/image_compare.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fuzz::writeInput(data, size, "fuzz_image.png");
  try {
    const cv::Mat image = render::readImageForCompare(path);
    // Keep the work per input bounded: huge declared sizes are the decoder's business, not ours.
    if (image.total() > 512 * 512) return 0;
    render::compareImages(image, image);
    const cv::Mat other(16, 16, CV_8UC3, cv::Scalar(10, 20, 30));
    render::compareImages(other, image);
  } catch (const core::InputError&) {
  }
  return 0;
}
