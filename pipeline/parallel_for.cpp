#include "pipeline/parallel_for.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "pipeline/progress.h"

namespace pipeline {

int threadCount(int requested, int count) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::max(1, std::min(count, requested > 0 ? requested : cores));
}

void parallelFor(int count, int threads, const std::function<void(int)>& work,
                 const ProgressCallback& progress) {
  if (count <= 0) return;
  std::atomic<int> next{0}, done{0};
  std::mutex mutex;  // guards failure, drawn and the progress calls
  std::exception_ptr failure;
  int drawn = 0;
  const int step = std::max(1, count / 100);
  const auto worker = [&] {
    for (int i = next++; i < count; i = next++) {
      try {
        work(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = count;  // hand out no more work
        return;
      }
      const int finished = ++done;
      if (progress && (finished == count || finished % step == 0)) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (finished > drawn && !failure) {  // another thread may have drawn a later count
          drawn = finished;
          progress(finished, count);
        }
      }
    }
  };
  std::vector<std::thread> pool;
  const int n = threadCount(threads, count);
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();  // the calling thread works too
  for (std::thread& t : pool) t.join();
  if (failure) {
    if (drawn > 0 && drawn < count && isatty(fileno(stderr)))
      std::fputc('\n', stderr);  // end the bar
    std::rethrow_exception(failure);
  }
}

ProgressCallback progressBar(const std::string& unit) {
  const auto start = std::chrono::steady_clock::now();
  if (isatty(fileno(stderr))) {
    return [unit, start](int done, int count) {
      drawProgress(unit.c_str(), done, count, secondsSince(start));
    };
  }
  return [unit, start, tenth = -1](int done, int count) mutable {
    const int now = count > 0 ? done * 10 / count : 10;
    if (now == tenth) return;
    tenth = now;
    printProgressLine(unit.c_str(), done, count, secondsSince(start));
  };
}

}  // namespace pipeline
