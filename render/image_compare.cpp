#include "render/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <opencv2/imgproc.hpp>

#include "core/input_error.h"
#include "core/module_loader.h"
#include "render/codec_module.h"
#include "render/image_header.h"
#include "render/image_io.h"
#include "render/png_codec.h"

namespace render {
namespace {

namespace fs = std::filesystem;

constexpr int kSsimWindow = 11;
constexpr double kSsimSigma = 1.5;
constexpr double kSsimC1 = (0.01 * 255) * (0.01 * 255);
constexpr double kSsimC2 = (0.03 * 255) * (0.03 * 255);
constexpr double kDiffDim = 0.3;       // brightness of the expected image under the differences
constexpr double kDiffAmplify = 10.0;  // gain on the absolute differences
const cv::Scalar kMagenta(255, 0, 255);
constexpr std::uint64_t kMaxImageSide = 65535;
constexpr std::uint64_t kMaxImagePixels = std::uint64_t(1) << 26;

std::string sizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

std::string depthText(int depth) {
  switch (depth) {
    case CV_8U:
      return "8-bit unsigned";
    case CV_8S:
      return "8-bit signed";
    case CV_16U:
      return "16-bit unsigned";
    case CV_16S:
      return "16-bit signed";
    case CV_32S:
      return "32-bit integer";
    case CV_32F:
      return "32-bit float";
    case CV_64F:
      return "64-bit float";
    default:
      return "depth " + std::to_string(depth);
  }
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

void checkOptions(const CompareOptions& o) {
  if (o.threshold < 0 || o.threshold > 255)
    throw core::InputError("threshold " + std::to_string(o.threshold) +
                           " is out of range, expected 0..255");
  if (!(o.max_fraction >= 0.0 && o.max_fraction <= 1.0))
    throw core::InputError("max fraction " + format("%g", o.max_fraction) +
                           " is out of range, expected 0..1");
  if (o.max_rms && !(*o.max_rms >= 0.0))
    throw core::InputError("max RMS " + format("%g", *o.max_rms) + " must be >= 0");
  if (o.shift_radius != 0 && o.shift_radius != 1)
    throw core::InputError("shift radius " + std::to_string(o.shift_radius) +
                           " is not supported, expected 0 or 1");
  if (o.min_ssim && !(*o.min_ssim >= -1.0 && *o.min_ssim <= 1.0))
    throw core::InputError("min SSIM " + format("%g", *o.min_ssim) +
                           " is out of range, expected -1..1");
}

void checkImage(const cv::Mat& m, const std::string& name) {
  if (m.empty()) throw core::InputError(name + ": image is empty");
  if (m.depth() != CV_8U)
    throw core::InputError(name + ": image is " + depthText(m.depth()) +
                           ", only 8-bit images can be compared");
  if (m.channels() != 1 && m.channels() != 3 && m.channels() != 4)
    throw core::InputError(name + ": image has " + std::to_string(m.channels()) +
                           " channels, expected 1, 3 or 4");
}

// Brings both images to the same channel count (BGR -> BGRA with alpha 255 against a BGRA image),
// or throws for pairs that are not like with like.
void makeComparable(const cv::Mat& expected, const cv::Mat& actual, const std::string& e_name,
                    const std::string& a_name, cv::Mat& e, cv::Mat& a) {
  checkImage(expected, e_name);
  checkImage(actual, a_name);
  if (expected.size() != actual.size())
    throw core::InputError("image sizes differ: " + e_name + " is " + sizeText(expected) + ", " +
                           a_name + " is " + sizeText(actual));
  const int ce = expected.channels(), ca = actual.channels();
  e = expected;
  a = actual;
  if (ce == ca) return;
  if (ce == 3 && ca == 4) {
    cv::cvtColor(expected, e, cv::COLOR_BGR2BGRA);
  } else if (ce == 4 && ca == 3) {
    cv::cvtColor(actual, a, cv::COLOR_BGR2BGRA);
  } else {
    throw core::InputError("cannot compare a " + std::to_string(ce) + "-channel image (" + e_name +
                           ") with a " + std::to_string(ca) + "-channel image (" + a_name +
                           "): grey and colour are not compared");
  }
}

// Per pixel, the largest channel of an 8-bit image, into out (CV_8U, one channel). planes is
// scratch space; passing the same buffers again reuses their memory.
void channelMax(const cv::Mat& m, std::vector<cv::Mat>& planes, cv::Mat& out) {
  if (m.channels() == 1) {
    m.copyTo(out);
    return;
  }
  cv::split(m, planes);
  cv::max(planes[0], planes[1], out);
  for (size_t c = 2; c < planes.size(); ++c) cv::max(out, planes[c], out);
}

// The work below runs in bands of rows with buffers reused from band to band: the working set stays
// small (cache-friendly, and few fresh pages: page faults dominate on some virtual machines).
constexpr int kBandRows = 32;

struct BandBuffers {
  cv::Mat padded, d, m, best, d_max, over2;
  std::vector<cv::Mat> planes;
};

// For each pixel p in rows [r0, r1) of `from`: min over the pixels q of `to` within 1 pixel of p
// and inside the image of max_c |from(p) - to(q)|, into b.best. Replicating `to`'s border adds only
// copies of in-image neighbours, so it is the same as skipping neighbours outside the image.
void nearestDifference(const cv::Mat& from, const cv::Mat& to, int r0, int r1, BandBuffers& b) {
  const int top = r0 == 0 ? 1 : 0, bottom = r1 == to.rows ? 1 : 0;
  cv::copyMakeBorder(to.rowRange(r0 - 1 + top, r1 + 1 - bottom), b.padded, top, bottom, 1, 1,
                     cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  const cv::Mat f = from.rowRange(r0, r1);
  bool first = true;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      cv::absdiff(f, b.padded(cv::Rect(1 + dx, 1 + dy, f.cols, f.rows)), b.d);
      channelMax(b.d, b.planes, first ? b.best : b.m);
      if (!first) cv::min(b.best, b.m, b.best);
      first = false;
    }
  }
}

// Fills the pixel metrics of r: over_mask, pixels_over, max_abs_diff(_at), rms.
void pixelMetrics(const cv::Mat& e, const cv::Mat& a, const CompareOptions& o, CompareResult& r) {
  r.over_mask.create(e.size(), CV_8U);
  BandBuffers b;
  double sum_sq = 0.0;
  for (int r0 = 0; r0 < e.rows; r0 += kBandRows) {
    const int r1 = std::min(e.rows, r0 + kBandRows);
    const cv::Mat eb = e.rowRange(r0, r1), ab = a.rowRange(r0, r1);
    cv::absdiff(eb, ab, b.d);
    channelMax(b.d, b.planes, b.d_max);
    double band_max = 0.0;
    cv::Point at;
    cv::minMaxLoc(b.d_max, nullptr, &band_max, nullptr, &at);
    if (static_cast<int>(band_max) > r.max_abs_diff) {
      r.max_abs_diff = static_cast<int>(band_max);
      r.max_abs_diff_at = cv::Point(at.x, at.y + r0);
    }
    sum_sq += cv::norm(eb, ab, cv::NORM_L2SQR);
    cv::Mat mask = r.over_mask.rowRange(r0, r1);
    if (o.shift_radius == 0) {
      cv::compare(b.d_max, o.threshold, mask, cv::CMP_GT);
    } else {
      nearestDifference(e, a, r0, r1, b);
      cv::compare(b.best, o.threshold, mask, cv::CMP_GT);
      nearestDifference(a, e, r0, r1, b);
      cv::compare(b.best, o.threshold, b.over2, cv::CMP_GT);
      cv::bitwise_or(mask, b.over2, mask);
    }
  }
  r.rms = std::sqrt(sum_sq / static_cast<double>(e.total() * e.channels()));
  r.pixels_over = cv::countNonZero(r.over_mask);
  if (r.pixels_over > 0) r.over_bounds = cv::boundingRect(r.over_mask);
}

// Rec. 601 luminance (OpenCV's BGR -> grey, rounded to 8 bits as MATLAB's rgb2gray does), as float.
void luminance32(const cv::Mat& m, cv::Mat& grey, cv::Mat& out) {
  if (m.channels() == 1) {
    m.convertTo(out, CV_32F);
    return;
  }
  cv::cvtColor(m, grey, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  grey.convertTo(out, CV_32F);
}

double ssimOfComparable(const cv::Mat& a, const cv::Mat& b) {
  const int half = kSsimWindow / 2;
  // "Valid" window positions: rows and columns [half, size - half). Small images: all pixels.
  const bool valid = a.cols >= kSsimWindow && a.rows >= kSsimWindow;
  const int margin = valid ? half : 0;
  const int out_begin = margin, out_end = a.rows - margin;
  const int c0 = margin, c1 = a.cols - margin;
  const cv::Size window(kSsimWindow, kSsimWindow);
  cv::Mat grey, x, y, product, mu_x, mu_y, b_xx, b_yy, b_xy;
  auto blur = [&](const cv::Mat& in, cv::Mat& out) {
    cv::GaussianBlur(in, out, window, kSsimSigma, kSsimSigma, cv::BORDER_REFLECT);
  };
  double sum = 0.0;
  for (int r0 = out_begin; r0 < out_end; r0 += kBandRows) {
    const int r1 = std::min(out_end, r0 + kBandRows);
    // The band plus the window's reach; it lies inside the image (valid) or is the whole image.
    const int b0 = valid ? r0 - half : 0, b1 = valid ? r1 + half : a.rows;
    luminance32(a.rowRange(b0, b1), grey, x);
    luminance32(b.rowRange(b0, b1), grey, y);
    blur(x, mu_x);
    blur(y, mu_y);
    cv::multiply(x, x, product);
    blur(product, b_xx);
    cv::multiply(y, y, product);
    blur(product, b_yy);
    cv::multiply(x, y, product);
    blur(product, b_xy);
    // The SSIM map in double. For identical images the numerator and the denominator are computed
    // identically, so SSIM is exactly 1.
    for (int row = r0 - b0; row < r1 - b0; ++row) {
      const float* mx = mu_x.ptr<float>(row);
      const float* my = mu_y.ptr<float>(row);
      const float* sxx = b_xx.ptr<float>(row);
      const float* syy = b_yy.ptr<float>(row);
      const float* sxy = b_xy.ptr<float>(row);
      double row_sum = 0.0;
      for (int c = c0; c < c1; ++c) {
        const double ux = mx[c], uy = my[c];
        const double vxx = sxx[c] - ux * ux, vyy = syy[c] - uy * uy, vxy = sxy[c] - ux * uy;
        row_sum += ((2 * ux * uy + kSsimC1) * (2 * vxy + kSsimC2)) /
                   ((ux * ux + uy * uy + kSsimC1) * (vxx + vyy + kSsimC2));
      }
      sum += row_sum;
    }
  }
  return sum / (static_cast<double>(c1 - c0) * static_cast<double>(out_end - out_begin));
}

// The expected image's grey at kDiffDim brightness plus kDiffAmplify x |e - a| (an alpha difference
// shows in all three colours), with the pixels over threshold in magenta.
cv::Mat diffImage(const cv::Mat& e, const cv::Mat& a, const cv::Mat& over_mask) {
  cv::Mat out(e.size(), CV_8UC3);
  cv::Mat grey, base, d, colour_diff;
  std::vector<cv::Mat> planes;
  for (int r0 = 0; r0 < e.rows; r0 += kBandRows) {
    const int r1 = std::min(e.rows, r0 + kBandRows);
    const cv::Mat eb = e.rowRange(r0, r1), ab = a.rowRange(r0, r1);
    if (e.channels() == 1) {
      cv::cvtColor(eb, base, cv::COLOR_GRAY2BGR);
    } else {
      cv::cvtColor(eb, grey, e.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
      cv::cvtColor(grey, base, cv::COLOR_GRAY2BGR);
    }
    cv::absdiff(eb, ab, d);
    if (d.channels() == 1) {
      cv::cvtColor(d, colour_diff, cv::COLOR_GRAY2BGR);
    } else if (d.channels() == 3) {
      colour_diff = d;
    } else {
      cv::split(d, planes);
      for (int c = 0; c < 3; ++c) cv::max(planes[c], planes[3], planes[c]);
      planes.pop_back();
      cv::merge(planes, colour_diff);
    }
    cv::Mat out_band = out.rowRange(r0, r1);
    cv::addWeighted(base, kDiffDim, colour_diff, kDiffAmplify, 0.0, out_band);  // saturates
  }
  out.setTo(kMagenta, over_mask);
  return out;
}

CompareResult compareNamed(const cv::Mat& expected, const cv::Mat& actual, const CompareOptions& o,
                           const std::string& e_name, const std::string& a_name) {
  checkOptions(o);
  cv::Mat e, a;
  makeComparable(expected, actual, e_name, a_name, e, a);

  CompareResult r;
  r.options = o;
  r.size = e.size();
  r.channels = e.channels();
  r.pixels_total = static_cast<long long>(e.total());
  pixelMetrics(e, a, o, r);
  r.fraction_over = static_cast<double>(r.pixels_over) / static_cast<double>(r.pixels_total);
  r.ssim = ssimOfComparable(e, a);

  if (r.fraction_over > o.max_fraction)
    r.failed.push_back("pixels over threshold " + format("%.4g%%", 100.0 * r.fraction_over) +
                       " > " + format("%.4g%%", 100.0 * o.max_fraction));
  if (o.max_rms && r.rms > *o.max_rms)
    r.failed.push_back("RMS " + format("%.4g", r.rms) + " > " + format("%.4g", *o.max_rms));
  if (o.min_ssim && r.ssim < *o.min_ssim)
    r.failed.push_back("SSIM " + format("%.5f", r.ssim) + " < " + format("%.5f", *o.min_ssim));
  r.passed = r.failed.empty();
  if (!r.passed || o.diff_when_passed) r.diff = diffImage(e, a, r.over_mask);
  r.compared = true;
  return r;
}

// Checks a PNG's chunk structure (complete chunks, CRCs, an IEND chunk) before decoding, so that a
// truncated or damaged file is one clean error instead of a decoder's message on stderr.
void checkPngStructure(const fs::path& path, const std::vector<unsigned char>& png) {
  auto be32 = [&](size_t i) { return readBigEndian(png, i, 4); };
  size_t pos = 8;
  while (pos + 12 <= png.size()) {
    const std::uint32_t length = be32(pos);
    if (pos + 12 + std::size_t(length) > png.size()) break;
    if (crc32(&png[pos + 4], 4 + std::size_t(length)) != be32(pos + 8 + length))
      throw core::InputError(
          path, "corrupt PNG (bad CRC in the chunk at byte " + std::to_string(pos) + ")");
    if (std::equal(&png[pos + 4], &png[pos + 8], "IEND")) return;
    pos += 12 + std::size_t(length);
  }
  throw core::InputError(
      path, "truncated PNG (no complete IEND chunk; " + std::to_string(png.size()) + " bytes)");
}

}  // namespace

std::string CompareResult::explanation() const {
  if (!compared) return "comparison not run";
  std::string s = passed ? "match: " : "MISMATCH: ";
  s += std::to_string(pixels_over) + " of " + std::to_string(pixels_total) + " pixels (" +
       format("%.4g%%", 100.0 * fraction_over) + ") differ by more than " +
       std::to_string(options.threshold) + " in some channel";
  if (options.shift_radius > 0) s += " even with a 1-pixel shift";
  s += " (allowed " + format("%.4g%%", 100.0 * options.max_fraction) + ")";
  if (!over_bounds.empty())
    s += " in x " + std::to_string(over_bounds.x) + ".." +
         std::to_string(over_bounds.x + over_bounds.width - 1) + ", y " +
         std::to_string(over_bounds.y) + ".." +
         std::to_string(over_bounds.y + over_bounds.height - 1);
  s += "; largest difference " + std::to_string(max_abs_diff);
  if (max_abs_diff > 0)
    s += " at (" + std::to_string(max_abs_diff_at.x) + ", " + std::to_string(max_abs_diff_at.y) +
         ")";
  s += "; RMS " + format("%.4g", rms) + "; SSIM " + format("%.5f", ssim);
  if (!failed.empty()) {
    s += "; failed:";
    for (size_t i = 0; i < failed.size(); ++i) s += (i ? ", " : " ") + failed[i];
  }
  return s;
}

CompareResult compareImages(const cv::Mat& expected, const cv::Mat& actual,
                            const CompareOptions& options) {
  return compareNamed(expected, actual, options, "expected", "actual");
}

cv::Mat readImageForCompare(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw core::InputError(path, "file not found");
  if (fs::is_directory(path, ec)) throw core::InputError(path, "is a folder, expected an image");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path, "cannot open");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  if (bytes.empty()) throw core::InputError(path, "empty file, expected an image");
  // Only the formats augscope reads, and a size bound from the header before any decoder runs: a
  // few bytes declaring a huge image would otherwise allocate gigabytes (found by tests/fuzz), and
  // OpenCV would hand other formats to readers such as GDCM's, which aborts on a malformed DICOM
  // file (regressions/compare/dicom_aborts_in_gdcm).
  const auto format = detectImageFormat(bytes);
  if (!format)
    throw core::InputError(path, "not a readable image (expected PNG, JPEG, TIFF or BMP)");
  const std::string name = imageFormatName(*format);
  const auto declared = declaredImageSize(*format, bytes);
  if (!declared || declared->width == 0 || declared->height == 0)
    throw core::InputError(path, "corrupt " + name + " (no image size in its header)");
  if (declared->width > kMaxImageSide || declared->height > kMaxImageSide ||
      declared->width * declared->height > kMaxImagePixels)
    throw core::InputError(path, name + " declares " + std::to_string(declared->width) + "x" +
                                     std::to_string(declared->height) + " pixels, more than the " +
                                     std::to_string(kMaxImagePixels) +
                                     " (e.g. 8192x8192) that are read");
  if (*format == ImageFormat::Png) checkPngStructure(path, bytes);
  cv::Mat image;
  try {
    image = *format == ImageFormat::Png
                ? decodePng(bytes)
                : core::moduleFunction<DecodeImage>(kCodecModule, kDecodeImage)(bytes);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) throw core::InputError(path, "not a readable image (corrupt or unsupported)");
  checkImage(image, path.filename().string());
  return image;
}

CompareResult compareImageFiles(const fs::path& expected, const fs::path& actual,
                                const CompareOptions& options) {
  checkOptions(options);
  const cv::Mat e = readImageForCompare(expected), a = readImageForCompare(actual);
  std::string e_name = expected.filename().string(), a_name = actual.filename().string();
  if (e_name == a_name) {
    e_name = expected.string();
    a_name = actual.string();
  }
  return compareNamed(e, a, options, e_name, a_name);
}

double meanSsim(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat x, y;
  makeComparable(a, b, "first", "second", x, y);
  return ssimOfComparable(x, y);
}

}  // namespace render
