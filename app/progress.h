// The progress bar of the long commands (batch, learn-valid) on stderr: "[####....] 12/225 <unit>,
// 3.4 s", redrawn in place; the caller serializes calls and throttles them (e.g. every 1%).
#pragma once

#include <cstdio>
#include <string>

namespace app {

inline void drawProgress(const char* unit, int done, int total, double seconds) {
  constexpr int kWidth = 40;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r[%s] %d/%d %s, %.1f s", bar.c_str(), done, total, unit, seconds);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace app
