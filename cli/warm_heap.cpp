#include "cli/warm_heap.h"

#include <malloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>

namespace cli {

void warmHeap() {
  constexpr std::size_t kThreshold = std::size_t(32) << 20;  // glibc's DEFAULT_MMAP_THRESHOLD_MAX
  constexpr std::size_t kHugePage = std::size_t(2) << 20;
  if (mallopt(M_MMAP_THRESHOLD, static_cast<int>(kThreshold)) == 0) return;  // not glibc's malloc
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  // Two blocks just under the threshold come from the heap, one after the other; freed, they are
  // the heap's free top, which later requests take first.
  void* blocks[2] = {};
  for (void*& block : blocks) {
    block = std::malloc(kThreshold - kHugePage);
    if (!block) continue;
    const auto begin = (reinterpret_cast<std::uintptr_t>(block) + kHugePage - 1) & ~(kHugePage - 1);
    const auto end =
        (reinterpret_cast<std::uintptr_t>(block) + kThreshold - kHugePage) & ~(kHugePage - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
  for (void* block : blocks) std::free(block);
}

}  // namespace cli
