// warmHeap: large buffers stay in the heap once freed, so a second one of the same size costs no
// page faults (glibc alone would return the first to the kernel and fault the second in afresh),
// and the reserved heap asks for transparent huge pages. Page faults are counted by the kernel
// (getrusage), not timed. Not in the sanitizer build: its allocator replaces glibc's.
#include "cli/warm_heap.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <fstream>
#include <string>

#ifndef AUGSCOPE_SANITIZED_TESTS
namespace cli {
namespace {

long minorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Faults taken to allocate, touch every page of, and free a buffer of `bytes`.
long faultsToTouch(std::size_t bytes) {
  const long before = minorFaults();
  auto* buffer = static_cast<volatile char*>(std::malloc(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) buffer[i] = 1;
  std::free(const_cast<char*>(buffer));
  return minorFaults() - before;
}

TEST(WarmHeap, SecondLargeBufferCostsNoFaults) {
  warmHeap();
  constexpr std::size_t kBytes = std::size_t(16) << 20;  // as assimp's OBJ reader asks for
  const long first = faultsToTouch(kBytes), second = faultsToTouch(kBytes);
  EXPECT_LE(first, 4096 + 64);  // at most one per 4 KB page
  EXPECT_LT(second, 64) << "the first buffer's pages were returned to the kernel";
  // The reservation is madvised for huge pages: the kernel lists such a region in smaps.
  std::ifstream smaps("/proc/self/smaps");
  int madvised = 0;
  for (std::string line; std::getline(smaps, line);) {
    if (line.rfind("VmFlags:", 0) == 0 && line.find(" hg") != std::string::npos) ++madvised;
  }
  EXPECT_GE(madvised, 1);
}

}  // namespace
}  // namespace cli
#endif
