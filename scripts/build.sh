#!/usr/bin/env bash
# Configures and builds augscope into build/ (or $1). Warnings are errors when CI=true.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
shift || true
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAUGSCOPE_WERROR=$werror "$@" >/dev/null
cmake --build "$dir" -j"$(nproc)"
