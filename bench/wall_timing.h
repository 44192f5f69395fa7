// Wall-clock timing for the benchmarks that report a median and a floor measured in the same run
// (Google Benchmark's own timing covers the whole iteration; these time one part of it).
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace bench {

inline double medianMs(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  return ms.empty() ? 0 : ms[ms.size() / 2];
}

template <typename F>
double timeMs(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace bench
