// parallelFor, the pool of batch, evaluate and learn-valid: every index exactly once for any thread
// count, results in index order, the first exception rethrown on the calling thread (where the
// hand-written pools it replaced could call std::terminate), progress counts that never go back.
#include "pipeline/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/run_command.h"

namespace {

TEST(ParallelFor, RunsEveryIndexOnceForAnyThreadCount) {
  for (int threads : {0, 1, 2, 3, 8}) {
    constexpr int kCount = 1000;
    std::vector<std::atomic<int>> calls(kCount);
    std::vector<int> squares(kCount, -1);
    pipeline::parallelFor(kCount, threads, [&](int i) {
      ++calls[i];
      squares[i] = i * i;
    });
    for (int i = 0; i < kCount; ++i) {
      ASSERT_EQ(calls[i].load(), 1) << "index " << i << ", threads " << threads;
      ASSERT_EQ(squares[i], i * i);
    }
  }
}

TEST(ParallelFor, NothingToDoCallsNothing) {
  int calls = 0;
  pipeline::parallelFor(
      0, 4, [&](int) { ++calls; }, [&](int, int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, RethrowsTheFirstErrorOnTheCallingThreadAndStopsHandingOutWork) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> started{0};
  try {
    pipeline::parallelFor(10000, 2, [&](int i) {
      ++started;
      if (i == 17) throw std::invalid_argument("bad item 17");
    });
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "bad item 17");
    EXPECT_EQ(std::this_thread::get_id(), caller);
  }
  EXPECT_GE(started.load(), 18);
  // No more work is handed out after a failure: exact with one thread (with two, the other may
  // finish every trivial item before the failure is recorded).
  started = 0;
  EXPECT_THROW(pipeline::parallelFor(10000, 1,
                                     [&](int i) {
                                       ++started;
                                       if (i == 17) throw std::invalid_argument("bad item 17");
                                     }),
               std::invalid_argument);
  EXPECT_EQ(started.load(), 18) << "work went on after the failure";
}

TEST(ParallelFor, ProgressNeverGoesBackAndEndsAtTheCount) {
  std::vector<int> seen;
  std::mutex mutex;
  pipeline::parallelFor(
      500, 4, [](int) {},
      [&](int done, int count) {
        const std::lock_guard<std::mutex> lock(mutex);
        EXPECT_EQ(count, 500);
        seen.push_back(done);
      });
  ASSERT_GE(seen.size(), 2u);
  for (size_t k = 1; k < seen.size(); ++k) EXPECT_GT(seen[k], seen[k - 1]);
  EXPECT_EQ(seen.back(), 500);
}

TEST(ParallelFor, ThreadCountIsBetweenOneAndTheWork) {
  EXPECT_EQ(pipeline::threadCount(4, 2), 2);
  EXPECT_EQ(pipeline::threadCount(1, 100), 1);
  EXPECT_GE(pipeline::threadCount(0, 100), 1);
  EXPECT_EQ(pipeline::threadCount(3, 0), 1);
}

}  // namespace

// Into a pipe (not a terminal) the progress is plain lines, one per tenth, with no carriage
// returns: a log of a batch stays readable.
TEST(ProgressBar, IsPlainLinesWhenStderrIsNotATerminal) {
  const std::filesystem::path out = testing_common::freshDir("progress_lines");
  const auto r = testing_common::runAugscope(
      {"batch", (testing_common::sourceDir() / "assets/examples").string(), "-n", "4", "--method",
       "gaussian", "--no-trace", "--no-resim", "--cache", testing_common::testCacheDir(), "--out",
       (out / "batch").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  int lines = 0;
  std::istringstream in(r.err);
  for (std::string line; std::getline(in, line);) {
    if (line.find(" augmentations, ") != std::string::npos &&
        line.find("/36 ") != std::string::npos)
      ++lines;
  }
  EXPECT_GE(lines, 2);   // at least the first and the last
  EXPECT_LE(lines, 11);  // at most one per tenth
  EXPECT_NE(r.err.find("36/36 augmentations, "), std::string::npos) << r.err;
  std::filesystem::remove_all(out);
}
