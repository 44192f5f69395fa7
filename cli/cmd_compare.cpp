// `augscope compare EXPECTED.png ACTUAL.png`: does ACTUAL match the golden image EXPECTED within
// tolerance? Exit code 0 when it does, 1 when it does not, 2 on bad input (missing or unreadable
// files, different sizes, grey against colour, options out of range). Prints one metric per line;
// on a mismatch writes a diff image (default ACTUAL-diff.png beside ACTUAL) through a temporary
// file and a rename. The rules are those of render/image_compare.h.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "core/input_error.h"
#include "render/image_compare.h"
#include "render/image_io.h"

namespace cli {
namespace {

namespace fs = std::filesystem;

// Numbers are kept as text and parsed here, so that a malformed value is bad input (exit code 2)
// like every other.
struct CompareCliOptions {
  std::string expected;
  std::string actual;
  std::string threshold;
  std::string max_fraction;
  std::string max_rms;
  std::string shift;
  std::string min_ssim;
  std::string diff;
};

double parseNumber(const char* option, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || errno == ERANGE || !std::isfinite(v))
    throw core::InputError(std::string(option) + ": \"" + text + "\" is not a number");
  return v;
}

int parseInteger(const char* option, const std::string& text) {
  const double v = parseNumber(option, text);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw core::InputError(std::string(option) + ": \"" + text + "\" is not an integer");
  return static_cast<int>(v);
}

fs::path defaultDiffPath(const fs::path& actual) {
  return actual.parent_path() / (actual.stem().string() + "-diff.png");
}

std::string printf1(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

int runCompare(const CompareCliOptions& o) {
  render::CompareOptions options;
  if (!o.threshold.empty()) options.threshold = parseInteger("--threshold", o.threshold);
  if (!o.max_fraction.empty()) options.max_fraction = parseNumber("--max-fraction", o.max_fraction);
  if (!o.max_rms.empty()) options.max_rms = parseNumber("--max-rms", o.max_rms);
  if (!o.shift.empty()) options.shift_radius = parseInteger("--shift", o.shift);
  if (!o.min_ssim.empty()) options.min_ssim = parseNumber("--min-ssim", o.min_ssim);
  const fs::path diff_path = o.diff.empty() ? defaultDiffPath(o.actual) : fs::path(o.diff);
  if (fs::absolute(diff_path).lexically_normal() == fs::absolute(o.expected).lexically_normal() ||
      fs::absolute(diff_path).lexically_normal() == fs::absolute(o.actual).lexically_normal())
    throw core::InputError(diff_path, "the diff image would overwrite an input image");

  const render::CompareResult r = render::compareImageFiles(o.expected, o.actual, options);

  std::printf("expected: %s\n", o.expected.c_str());
  std::printf("actual: %s\n", o.actual.c_str());
  std::printf("size: %dx%d, compared on %d channel%s\n", r.size.width, r.size.height, r.channels,
              r.channels == 1 ? "" : "s");
  std::printf("pixels over threshold: %lld of %lld (%s), allowed %s (threshold %d, shift %d)\n",
              r.pixels_over, r.pixels_total, printf1("%.4g%%", 100.0 * r.fraction_over).c_str(),
              printf1("%.4g%%", 100.0 * options.max_fraction).c_str(), options.threshold,
              options.shift_radius);
  if (r.max_abs_diff > 0) {
    std::printf("max abs diff: %d at (%d, %d)\n", r.max_abs_diff, r.max_abs_diff_at.x,
                r.max_abs_diff_at.y);
  } else {
    std::printf("max abs diff: 0\n");
  }
  std::printf("rms: %s%s\n", printf1("%.4g", r.rms).c_str(),
              options.max_rms ? (" (max " + printf1("%.4g", *options.max_rms) + ")").c_str()
                              : " (not checked)");
  std::printf("ssim: %s%s\n", printf1("%.5f", r.ssim).c_str(),
              options.min_ssim ? (" (min " + printf1("%.5f", *options.min_ssim) + ")").c_str()
                               : " (not checked)");
  std::printf("result: %s\n", r.explanation().c_str());
  if (r.passed) return 0;

  std::error_code ec;
  if (diff_path.has_parent_path()) fs::create_directories(diff_path.parent_path(), ec);
  if (ec) throw core::InputError(diff_path, "cannot create its folder: " + ec.message());
  render::writePng(diff_path, r.diff,
                   {{"Software", "augscope compare"},
                    {"augscope:expected", o.expected},
                    {"augscope:actual", o.actual},
                    {"augscope:result", r.explanation()}});
  std::printf("diff: %s\n", diff_path.string().c_str());
  return 1;
}

}  // namespace

Runner setupCompare(CLI::App& sub) {
  auto o = std::make_shared<CompareCliOptions>();
  sub.add_option("expected", o->expected, "Expected (golden) image")->required();
  sub.add_option("actual", o->actual, "Actual image")->required();
  sub.add_option("--threshold", o->threshold,
                 "A pixel differs when a channel differs by more than this (0..255, default 5)");
  sub.add_option("--max-fraction", o->max_fraction,
                 "Fraction of pixels allowed to differ (0..1, default 0.001)");
  sub.add_option("--max-rms", o->max_rms, "Largest RMS difference allowed (0..255; default: any)");
  sub.add_option("--shift", o->shift,
                 "1: a pixel matches if any pixel of the other image within 1 pixel does (0 or 1)");
  sub.add_option("--min-ssim", o->min_ssim, "Smallest mean SSIM allowed (-1..1; default: any)");
  sub.add_option("--diff", o->diff,
                 "Where to write the diff image on a mismatch (ACTUAL-diff.png)");
  return [o] { return runCompare(*o); };
}

}  // namespace cli
