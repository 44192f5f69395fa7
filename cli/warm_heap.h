// Large buffers from a warm heap. glibc serves a request above its mmap threshold with fresh
// pages from the kernel and returns them when freed, so every such buffer is faulted in 4 KB at
// a time, again and again; on this project's VMs a fault costs about 10 µs, and assimp's OBJ
// importer alone zeroes two 16 MB buffers per file (docs/benchmarks.md). warmHeap() raises the
// threshold to glibc's maximum (32 MB) so that freed buffers stay in the heap for reuse, and
// reserves the heap's first 64 MB with transparent huge pages requested (MADV_HUGEPAGE: one
// fault per 2 MB where the kernel's THP mode is "madvise", Debian's default). Untouched, the
// reservation is address space only. For the command-line program's main(), before any work; a
// library must not change its host's allocator.
#pragma once

namespace cli {

void warmHeap();

}  // namespace cli
