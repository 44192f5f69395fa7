#!/usr/bin/env bash
# Sets up everything (Debian packages), builds, and runs the whole test suite through ctest:
# first the normal build, then a clang AddressSanitizer + UndefinedBehaviorSanitizer build, then
# short libFuzzer runs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/check_format.sh
start=$(date +%s)
bash scripts/build.sh build
ctest --test-dir build --output-on-failure --no-tests=error -j2 --timeout 600
echo "test.sh: normal build and tests took $(( $(date +%s) - start )) s"
# Then one clang build with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/; skip it with
# AUGSCOPE_SANITIZE_TESTS=0). Its libraries carry libFuzzer's coverage hooks too (AUGSCOPE_FUZZ), so
# they compile once for both the sanitized test suite and the fuzz targets; UBSan leaves Eigen's
# and libstdc++'s inline code alone (cmake/sanitizer_ignorelist.txt), so that it stays inlined.
# clang at -O1 with line tables only (ASan's reports keep file:line) compiles much faster than
# GCC's -O2 -g ASan build (docs/benchmarks.md), and the libraries compile as a unity build (half
# the CPU time). The build leaves out what this stage does not run (the Python module, bench/,
# tools/, the *_gl_test.cpp binaries).
# Tests that draw through OSMesa (ctest label RENDERS_GL: the *_gl_test.cpp files, see
# tests/CMakeLists.txt) are left out of this stage, and not built: Debian's libOSMesa.so.8 carries
# its own allocation paths (statically linked LLVM) that ASan's interceptors mismatch, reporting
# alloc-dealloc-mismatch and double frees inside OSMesaDestroyContext on a trivial quad render; the
# normal build runs them. Warnings stay warnings here (the normal build has them as errors).
# This build also registers the weight-0 test objective (AUGSCOPE_TEST_OBJECTIVE,
# docs/adding_an_objective.md), which the objective-list tests must then find everywhere.
if [ "${AUGSCOPE_SANITIZE_TESTS:-1}" = "1" ]; then
  start=$(date +%s)
  # build.sh's settings, with these -D values after (and so over) its own; every target
  AUGSCOPE_BUILD_TARGETS= bash scripts/build.sh build-asan -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
    -DAUGSCOPE_FUZZ=ON -DAUGSCOPE_BENCH=OFF -DAUGSCOPE_PYTHON=OFF -DAUGSCOPE_WERROR=OFF \
    -DAUGSCOPE_TEST_OBJECTIVE=ON
  echo "test.sh: sanitizer build took $(( $(date +%s) - start )) s"
  # LeakSanitizer is on; tests/fuzz/lsan_suppressions.txt lists the third-party leaks we cannot
  # free.
  # FuzzRegression.* replays every committed fuzz finding and seed through its fuzz target.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan_suppressions.txt:print_suppressions=0 \
    ctest --test-dir build-asan --output-on-failure --no-tests=error -j2 --timeout 900 \
      -LE RENDERS_GL
  echo "test.sh: sanitizer build and tests took $(( $(date +%s) - start )) s"
fi
# Then each libFuzzer target (tests/fuzz/, built above) for AUGSCOPE_FUZZ_SECONDS (25 s) on a
# scratch copy of its seed corpus, nproc targets at a time (skip with AUGSCOPE_FUZZ_TESTS=0). A
# finding is left in build-asan/findings/ and fails the stage; commit it under
# tests/fuzz/regressions/<target>/.
fuzzSmoke() {
  local target=$1 corpus status
  corpus=$(mktemp -d)
  cp -r "tests/fuzz/corpus/$target/." "$corpus/"
  LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan_suppressions.txt:print_suppressions=0 \
    build-asan/tests/fuzz/${target}_fuzz "$corpus" -max_total_time="${AUGSCOPE_FUZZ_SECONDS:-25}" \
    -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="build-asan/findings/$target-" >"build-asan/findings/$target.log" 2>&1 &&
    status=0 || status=$?
  echo "$status" >"build-asan/findings/$target.status"  # libFuzzer's: 0 unless it found something
  rm -rf "$corpus"
}
if [ "${AUGSCOPE_SANITIZE_TESTS:-1}" = "1" ] && [ "${AUGSCOPE_FUZZ_TESTS:-1}" = "1" ]; then
  start=$(date +%s)
  rm -rf build-asan/findings
  mkdir -p build-asan/findings
  targets=(scene recording pcd mesh urdf augmentations trace compare dataset cloud)
  running=0
  for target in "${targets[@]}"; do
    if [ "$running" -ge "$(nproc)" ]; then
      wait -n
      running=$((running - 1))
    fi
    fuzzSmoke "$target" &
    running=$((running + 1))
  done
  wait
  found=0
  for target in "${targets[@]}"; do
    units=$(sed -n 's/^stat::number_of_executed_units: *//p' "build-asan/findings/$target.log")
    echo "fuzz $target: ${units:-0} inputs, exit status $(cat "build-asan/findings/$target.status")"
    grep -E "^(==|SUMMARY)" "build-asan/findings/$target.log" || true
    if ls build-asan/findings/"$target"-* >/dev/null 2>&1 ||
       [ "$(cat "build-asan/findings/$target.status")" != "0" ]; then
      echo "test.sh: fuzz target $target found a crash: build-asan/findings/$target-*" >&2
      found=1
    fi
    # A target that did not start (or ran a handful of inputs) tested nothing.
    if [ "${units:-0}" -lt "${AUGSCOPE_FUZZ_MIN_UNITS:-50}" ]; then
      echo "test.sh: fuzz target $target ran ${units:-0} inputs, fewer than ${AUGSCOPE_FUZZ_MIN_UNITS:-50}" >&2
      found=1
    fi
  done
  [ "$found" = "0" ] || exit 1
  echo "test.sh: fuzz smoke runs took $(( $(date +%s) - start )) s"
fi
