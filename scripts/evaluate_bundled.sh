#!/usr/bin/env bash
# The evaluation of docs/evaluation.md: 25 augmentations of every bundled recording with each
# method (the Gaussian baseline, optimize with the tilt rule, optimize with the learned validity
# model scenes/engine_bay_valid_model.json; optimize is the default solver), seed 0, then
# `augscope evaluate` over accepted augmentations and over all of them.
# Usage: scripts/evaluate_bundled.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/evaluation}
A=$build/augscope
rm -rf "$out"
$A batch assets/examples --seed 0 --no-trace --method gaussian --out "$out/runs/gaussian"
$A batch assets/examples --seed 0 --no-trace --out "$out/runs/optimize"
$A batch assets/examples --seed 0 --no-trace --valid-model scenes/engine_bay_valid_model.json \
  --out "$out/runs/optimize_learned"
runs=("$out/runs/gaussian" "$out/runs/optimize" "$out/runs/optimize_learned")
$A evaluate "${runs[@]}" --seed 0 --out "$out/accepted" | tee "$out/accepted.md"
$A evaluate "${runs[@]}" --seed 0 --include-rejected --out "$out/all" | tee "$out/all.md"
echo "evaluate_bundled.sh: tables and figures in $out/accepted and $out/all"
