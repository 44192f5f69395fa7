#!/usr/bin/env bash
# Sets up everything (Debian packages), builds, and runs the whole test suite through ctest:
# first the normal build, then an AddressSanitizer + UndefinedBehaviorSanitizer build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
start=$(date +%s)
bash scripts/build.sh build
ctest --test-dir build --output-on-failure -j2 --timeout 600
echo "test.sh: normal build and tests took $(( $(date +%s) - start )) s"
# Then an AddressSanitizer + UndefinedBehaviorSanitizer build of the tests (skip it with
# AUGSCOPE_SANITIZE_TESTS=0). Warnings stay warnings there: GCC 12 with -fsanitize reports false
# -Wmaybe-uninitialized inside libstdc++'s <regex> and <functional>. Tests that render with
# OSMesa are left out of this stage: Debian's libOSMesa.so.8 carries its own allocation paths
# (statically linked LLVM) that ASan's interceptors mismatch, reporting alloc-dealloc-mismatch and
# double frees inside OSMesaDestroyContext on a trivial quad render; the normal build runs them.
if [ "${AUGSCOPE_SANITIZE_TESTS:-1}" = "1" ]; then
  start=$(date +%s)
  bash scripts/build.sh build-asan -DAUGSCOPE_SANITIZE=ON -DAUGSCOPE_BENCH=OFF -DAUGSCOPE_WERROR=OFF
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j2 --timeout 900 \
      -E "Renderer|Demo|Golden|View|Video|Inspect|RenderCommand"
  echo "test.sh: sanitizer build and tests took $(( $(date +%s) - start )) s"
fi
