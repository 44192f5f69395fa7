// Image comparison: decides whether an ACTUAL image matches an EXPECTED (golden) image within
// tolerances, explains why not, and draws a diff image. It is the engine of `augscope compare` and
// of the golden-image tests (tests/golden/).
//
// Images are 8-bit cv::Mat with 1 (grey), 3 (BGR) or 4 (BGRA) channels, as cv::imread gives them.
// Like is compared with like:
//   - equal channel counts are compared channel by channel;
//   - BGRA against BGR: the BGR image counts as opaque (alpha 255), so the colours are compared and
//     the BGRA image's alpha is checked against 255 in the same per-channel test;
//   - grey against colour, 16-bit or float images, different sizes: an error (core::InputError,
//     header-only, so render still does not link augment), never a silent conversion.
//
// Metrics (all in 0..255 units):
//   - a pixel is *over threshold* when some channel differs by more than `threshold`. With
//     shift_radius 1 (VTK's "AllowShift") a pixel of one image is within threshold when any pixel
//     of the other image in the 3x3 neighbourhood at the same place is; this is tested both ways
//     (expected -> actual and actual -> expected) and the pixel is over threshold when either
//     fails, so the test is symmetric. Neighbours outside the image are not considered.
//   - max_abs_diff: the largest per-channel |expected - actual| at the same pixel (no shift).
//   - rms: sqrt(mean over pixels and channels of (expected - actual)^2) (no shift).
//   - ssim: mean SSIM (Wang, Bovik, Sheikh & Simoncelli 2004) of the luminances (Rec. 601 grey of
//   the
//     colour channels; alpha ignored), with an 11x11 Gaussian window of sigma 1.5,
//     C1 = (0.01*255)^2, C2 = (0.03*255)^2, averaged over the window positions that lie fully
//     inside the image ("valid" filtering, as in the reference implementation); images smaller than
//     11 pixels in a dimension average over all pixels with reflected borders.
// The images match when fraction_over <= max_fraction, and rms <= max_rms and ssim >= min_ssim
// where those are given. Defaults follow Filament's golden tests: threshold 5, 0.1% of pixels.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace render {

struct CompareOptions {
  int threshold = 5;               // per-channel, 0..255; a pixel differs when a channel exceeds it
  double max_fraction = 0.001;     // of all pixels allowed over threshold, 0..1
  std::optional<double> max_rms;   // unset: not checked
  int shift_radius = 0;            // 0 or 1
  std::optional<double> min_ssim;  // unset: not checked (but always computed)
  bool diff_when_passed = false;   // draw the diff image also when the images match
};

// The outcome of one comparison. A default-constructed result has not been run (compared == false)
// and explains itself as such.
struct CompareResult {
  bool compared = false;
  bool passed = false;
  CompareOptions options;
  cv::Size size;
  int channels = 0;
  long long pixels_total = 0;
  long long pixels_over = 0;   // over threshold (after the shift allowance)
  double fraction_over = 0.0;  // pixels_over / pixels_total
  cv::Rect over_bounds;        // bounding box of the pixels over threshold (empty if none)
  int max_abs_diff = 0;
  cv::Point max_abs_diff_at{-1, -1};  // (x, y) of one pixel with the largest difference
  double rms = 0.0;
  double ssim = 0.0;
  std::vector<std::string> failed;  // one entry per failed tolerance, e.g. "SSIM 0.912 < 0.95"
  cv::Mat over_mask;                // CV_8U, 255 where over threshold
  // BGR: the expected image's grey at 30% brightness, plus 10x the absolute colour differences,
  // with the pixels over threshold in magenta (255, 0, 255). Drawn when the comparison fails (or
  // with diff_when_passed); empty otherwise.
  cv::Mat diff;

  // One line: how many pixels differ and by how much, and which tolerances failed.
  std::string explanation() const;
};

// Compares two images (see the header comment for the rules). Throws core::InputError for
// images that cannot be compared (empty, not 8-bit, different sizes, grey against colour) and for
// options out of range (threshold outside 0..255, max_fraction outside 0..1, shift_radius not 0/1).
CompareResult compareImages(const cv::Mat& expected, const cv::Mat& actual,
                            const CompareOptions& options = {});

// Reads a PNG, JPEG, TIFF or BMP image of at most 2^26 pixels (by its header, before decoding),
// unchanged (alpha kept), 8-bit with 1, 3 or 4 channels. Throws core::InputError naming the file
// when it is missing, unreadable, of another format, too large or not decodable.
cv::Mat readImageForCompare(const std::filesystem::path& path);

// readImageForCompare on both files, then compareImages; errors name the files.
CompareResult compareImageFiles(const std::filesystem::path& expected,
                                const std::filesystem::path& actual,
                                const CompareOptions& options = {});

// Mean SSIM of two 8-bit images of equal size and channel count (luminance of colour images).
double meanSsim(const cv::Mat& a, const cv::Mat& b);

}  // namespace render
