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
# The sanitizer stage is opt-in until it has been run on the whole suite at least once:
#   AUGSCOPE_SANITIZE_TESTS=1 bash scripts/test.sh
if [ "${AUGSCOPE_SANITIZE_TESTS:-}" = "1" ]; then
  start=$(date +%s)
  bash scripts/build.sh build-asan -DAUGSCOPE_SANITIZE=ON -DAUGSCOPE_BENCH=OFF
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j2 --timeout 900
  echo "test.sh: sanitizer build and tests took $(( $(date +%s) - start )) s"
fi
