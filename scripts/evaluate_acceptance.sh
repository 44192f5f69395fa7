#!/usr/bin/env bash
# The acceptance table of docs/acceptance.md: 25 augmentations per recording, seed 0, one draw each,
# with both part-1 solvers (contact, the default, and paper), on the bundled engine bay and on
# generated engine-bay-like scenes (augscope generate-scene, seeds 1 2 3 by default), then
# `augscope evaluate` over the accepted augmentations of each scene.
# Usage: scripts/evaluate_acceptance.sh [BUILD_DIR] [OUT_DIR] [SCENE_SEED...]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/acceptance}
shift $(( $# > 2 ? 2 : $# ))
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
A=$build/augscope
rm -rf "$out"
mkdir -p "$out"

evaluateScene() {  # name, folder of recordings
  local name=$1 recordings=$2
  for solver in contact paper; do
    $A batch "$recordings" --seed 0 --no-trace --solver "$solver" -j "$(nproc)" \
      --out "$out/$name/$solver" | tail -n 1
  done
  $A evaluate "$out/$name/contact" "$out/$name/paper" --seed 0 --out "$out/$name/evaluation" \
    > "$out/$name/evaluation.md"
  echo "== $name"
  cat "$out/$name/evaluation.md"
}

evaluateScene bundled assets/examples
for seed in "${seeds[@]}"; do
  $A generate-scene --seed "$seed" --out "$out/scenes/scene_$seed" > /dev/null
  evaluateScene "generated_$seed" "$out/scenes/scene_$seed/examples"
done
echo "evaluate_acceptance.sh: tables in $out/*/evaluation.md"
