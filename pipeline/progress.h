// The progress of the long commands (batch, learn-valid) on stderr. On a terminal a bar,
// "[####....] 12/225 <unit>, 3.4 s", redrawn in place; into a file or pipe plain lines, one per
// tenth of the work, so a log holds no carriage-return fragments. The caller serializes calls and
// throttles them (e.g. every 1%). Also the elapsed-time helper the commands' reports use.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace pipeline {

// Seconds of wall time since `start` (steady clock).
inline double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

inline void drawProgress(const char* unit, int done, int total, double seconds) {
  constexpr int kWidth = 40;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r[%s] %d/%d %s, %.1f s", bar.c_str(), done, total, unit, seconds);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

// The line for a log: "12/225 <unit>, 3.4 s".
inline void printProgressLine(const char* unit, int done, int total, double seconds) {
  std::fprintf(stderr, "%d/%d %s, %.1f s\n", done, total, unit, seconds);
  std::fflush(stderr);
}

}  // namespace pipeline
