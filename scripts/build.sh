#!/usr/bin/env bash
# Configures and builds augscope into build/ (or $1): every target, or only those named in
# AUGSCOPE_BUILD_TARGETS (e.g. "augscope": the command and its libraries, no tests or benchmarks).
# Warnings are errors when CI=true.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
shift || true
werror=OFF
ci_flags=()
# In CI: warnings are errors, and no debug info: the same -O2 code (GCC's -g never changes it) in
# less compile time (docs/benchmarks.md).
if [ "${CI:-}" = "true" ]; then
  werror=ON
  ci_flags=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG")
fi
# The libraries and the test binaries compile as unity builds (batches of 8 files; the -O3 hot path
# stays out), and the test files at -O1 (the libraries they test keep the build type's -O2): less
# CPU time from clean, the same test times (docs/benchmarks.md). Pass -DAUGSCOPE_UNITY_LIBRARIES=OFF
# -DAUGSCOPE_UNITY_TESTS=OFF for one-file incremental rebuilds.
# A new build folder uses Ninja, which compiles a library's files while the libraries it links are
# still building (make waits for them): the two cores stay busy (docs/benchmarks.md). A folder
# configured before keeps its generator.
generator=()
[ -f "$dir/CMakeCache.txt" ] || generator=(-G Ninja)
cmake -S . -B "$dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAUGSCOPE_WERROR=$werror \
  -DAUGSCOPE_UNITY_LIBRARIES=ON -DAUGSCOPE_UNITY_TESTS=ON -DAUGSCOPE_TEST_OPTIMIZATION=-O1 \
  "${ci_flags[@]}" "$@" >/dev/null
targets=()
for t in ${AUGSCOPE_BUILD_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$dir" -j"$(nproc)" "${targets[@]}"
