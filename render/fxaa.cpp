#include "render/fxaa.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace render {
namespace {

// Near FXAA's "quality 12" preset: edges below 1/12 absolute or 1/8 of the brightest neighbour are
// left alone, the sub-pixel term is at 3/4, and the end search takes 12 steps that lengthen with
// distance (whole pixels, so each sample along the edge is the mean of two pixels' lumas).
constexpr float kEdgeMin = 1.0f / 12.0f;
constexpr float kEdgeRelative = 1.0f / 8.0f;
constexpr float kSubpixel = 0.75f;
constexpr std::array<int, 12> kStep = {1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 4, 8};

// Luma (Rec. 601, 8-bit) of each pixel composited over the background, read in [0, 1].
struct LumaPlane {
  int w = 0, h = 0;
  const cv::Mat& v;  // CV_8U
  float at(int x, int y) const {
    return v.at<uchar>(std::clamp(y, 0, h - 1), std::clamp(x, 0, w - 1)) * (1.0f / 255);
  }
  // The luma half way between pixel (x, y) and pixel (x + dx, y + dy).
  float between(int x, int y, int dx, int dy) const {
    return 0.5f * (at(x, y) + at(x + dx, y + dy));
  }
};

// Into `luma`, reused from call to call (a fresh plane per frame costs more in page faults than the
// luma itself): OpenCV's grey conversion (the same weights), plus (1 − alpha) · the background's
// luma for what is not opaque.
LumaPlane lumaPlane(const cv::Mat& bgra, const Eigen::Vector3f& background, cv::Mat& luma,
                    cv::Mat& alpha) {
  cv::cvtColor(bgra, luma, cv::COLOR_BGRA2GRAY);
  const double bg = 0.299 * background.x() + 0.587 * background.y() + 0.114 * background.z();
  cv::extractChannel(bgra, alpha, 3);
  if (bg > 0 && cv::countNonZero(alpha != 255) > 0) {
    cv::addWeighted(luma, 1.0, alpha, -bg, 255.0 * bg, luma);
  }
  return {bgra.cols, bgra.rows, luma};
}

// How far to blend pixel (x, y) toward its neighbour across the edge, and which neighbour; 0 when
// the pixel is not on an edge.
struct Blend {
  float amount = 0;
  int dx = 0, dy = 0;
};

Blend edgeBlend(const LumaPlane& l, int x, int y) {
  const float m = l.at(x, y);
  const float n = l.at(x, y - 1), s = l.at(x, y + 1), e = l.at(x + 1, y), w = l.at(x - 1, y);
  const float lo = std::min({m, n, s, e, w}), hi = std::max({m, n, s, e, w});
  const float range = hi - lo;
  if (range < std::max(kEdgeMin, hi * kEdgeRelative)) return {};
  const float ne = l.at(x + 1, y - 1), nw = l.at(x - 1, y - 1);
  const float se = l.at(x + 1, y + 1), sw = l.at(x - 1, y + 1);

  // A horizontal edge changes along y: its second differences across y dominate.
  const float across_y =
      std::abs(nw + sw - 2 * w) + 2 * std::abs(n + s - 2 * m) + std::abs(ne + se - 2 * e);
  const float across_x =
      std::abs(nw + ne - 2 * n) + 2 * std::abs(w + e - 2 * m) + std::abs(sw + se - 2 * s);
  const bool horizontal = across_y >= across_x;

  // The neighbour across the edge: the side with the larger step from the centre.
  const float before = horizontal ? n : w, after = horizontal ? s : e;
  const float g_before = std::abs(before - m), g_after = std::abs(after - m);
  const int sign = g_after >= g_before ? 1 : -1;
  const float side = sign > 0 ? after : before;
  const float gradient = 0.25f * std::max(g_before, g_after);
  const float edge_luma = 0.5f * (m + side);
  const int nx = horizontal ? 0 : sign, ny = horizontal ? sign : 0;  // across
  const int ax = horizontal ? 1 : 0, ay = horizontal ? 0 : 1;        // along

  // Walk both ways along the edge, half a pixel across it, until the luma leaves the edge's.
  int dist1 = 0, dist2 = 0;
  float d1 = 0, d2 = 0;
  bool done1 = false, done2 = false;
  for (std::size_t i = 0; i < kStep.size() && !(done1 && done2); ++i) {
    if (!done1) {
      dist1 += kStep[i];
      d1 = l.between(x - dist1 * ax, y - dist1 * ay, nx, ny) - edge_luma;
      done1 = std::abs(d1) >= gradient;
    }
    if (!done2) {
      dist2 += kStep[i];
      d2 = l.between(x + dist2 * ax, y + dist2 * ay, nx, ny) - edge_luma;
      done2 = std::abs(d2) >= gradient;
    }
  }
  // Only the end where the edge turns toward the centre's side bends this pixel.
  const float end_delta = dist1 < dist2 ? d1 : d2;
  const bool centre_darker = m < edge_luma;
  float amount = (end_delta < 0) != centre_darker
                     ? 0.5f - float(std::min(dist1, dist2)) / float(dist1 + dist2)
                     : 0.0f;

  const float average = (2 * (n + s + e + w) + ne + nw + se + sw) / 12;
  float subpixel = std::clamp(std::abs(average - m) / range, 0.0f, 1.0f);
  subpixel = subpixel * subpixel * (3 - 2 * subpixel);  // smoothstep
  amount = std::max(amount, subpixel * subpixel * kSubpixel);
  return {amount, nx, ny};
}

}  // namespace

void smoothEdges(cv::Mat& bgra, const Eigen::Vector3f& background) {
  CV_Assert(bgra.type() == CV_8UC4);
  struct Change {
    int x;
    cv::Vec4b color;
  };
  // The calling thread's buffers, reused from frame to frame; the workers below reach them through
  // these references (a thread_local named inside the lambda would be the worker's own).
  thread_local struct {
    cv::Mat luma, alpha, hi, lo;
    std::vector<std::vector<Change>> changes;
  } buffers;
  cv::Mat &luma = buffers.luma, &alpha = buffers.alpha, &hi = buffers.hi, &lo = buffers.lo;
  std::vector<std::vector<Change>>& changes = buffers.changes;
  const LumaPlane l = lumaPlane(bgra, background, luma, alpha);
  // The brightest and darkest of each pixel and its four neighbours, for a quick test that passes
  // every pixel edgeBlend can change (its own test, in floats, decides).
  const cv::Mat cross = cv::getStructuringElement(cv::MORPH_CROSS, {3, 3});
  cv::dilate(luma, hi, cross, {-1, -1}, 1, cv::BORDER_REPLICATE);
  cv::erode(luma, lo, cross, {-1, -1}, 1, cv::BORDER_REPLICATE);
  const int min_range = int(kEdgeMin * 255);
  if (changes.size() < std::size_t(bgra.rows)) changes.resize(bgra.rows);
  // Every row's changes are found from the unchanged image, then written: rows are independent,
  // so any split gives the same bytes.
  cv::parallel_for_(cv::Range(0, bgra.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const uchar* row_hi = hi.ptr<uchar>(y);
      const uchar* row_lo = lo.ptr<uchar>(y);
      std::vector<Change>& row_changes = changes[y];
      row_changes.clear();
      for (int x = 0; x < bgra.cols; ++x) {
        const int range = row_hi[x] - row_lo[x];
        if (range < min_range || 8 * range < row_hi[x]) continue;
        const Blend b = edgeBlend(l, x, y);
        if (b.amount <= 0) continue;
        const int qx = std::clamp(x + b.dx, 0, bgra.cols - 1);
        const int qy = std::clamp(y + b.dy, 0, bgra.rows - 1);
        const cv::Vec4b& p = bgra.at<cv::Vec4b>(y, x);
        const cv::Vec4b& q = bgra.at<cv::Vec4b>(qy, qx);
        Change change{x, {}};
        for (int c = 0; c < 4; ++c) {
          change.color[c] = cv::saturate_cast<uchar>((1 - b.amount) * p[c] + b.amount * q[c]);
        }
        row_changes.push_back(change);
      }
    }
  });
  for (int y = 0; y < bgra.rows; ++y) {
    cv::Vec4b* row = bgra.ptr<cv::Vec4b>(y);
    for (const Change& change : changes[y]) row[change.x] = change.color;
  }
}

}  // namespace render
