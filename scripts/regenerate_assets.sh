#!/usr/bin/env bash
# Regenerates every generated asset from its committed generator, in one command:
#   1. the engine-bay meshes      assets/meshes/*.obj        (tools/gen_engine_bay.cpp)
#   2. the bimanual robot         assets/robot/*             (tools/gen_robot.cpp)
#   3. the recordings             assets/examples/*.json     (augscope simulate over
#                                                             assets/examples/scripts/*.json)
# It (re)builds the two tools and augscope first. Everything is deterministic: a second run
# leaves the files unchanged. The recordings are written only when every script succeeded; a
# recording whose script was removed is deleted.
#
# Usage: scripts/regenerate_assets.sh [BUILD_DIR]      (default: build; JOBS=N for -jN, default 2)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
jobs="${JOBS:-2}"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" --target gen_engine_bay gen_robot augscope -j"$jobs"

"$build/tools/gen_engine_bay" "$root/assets/meshes"
"$build/tools/gen_robot" "$root/assets/robot"

# augscope writes the recordings only after every script succeeded.
"$build/augscope" simulate "$root"/assets/examples/scripts/*.json --out "$root/assets/examples"
# Recordings are named after their scripts (NAME.json both); drop those whose script is gone.
for recording in "$root"/assets/examples/*.json; do
  if [ ! -f "$root/assets/examples/scripts/$(basename "$recording")" ]; then
    echo "removing $recording (no script)"
    rm -f "$recording"
  fi
done
echo "regenerated assets/meshes, assets/robot and assets/examples"
