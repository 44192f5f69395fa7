#!/usr/bin/env bash
# Sets up everything (Debian packages), builds, and runs the main job on the bundled engine-bay
# scene: the scene report, 25 augmentations of the rope draped over the engine (in contact) with
# their figures and a video of one optimization, the paper's solver beside the default one on the
# same draws, a batch over every bundled recording, and that
# batch as an HDF5 training set (out/dataset.hdf5).
# Outputs go to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
AUGSCOPE_BUILD_TARGETS=augscope bash scripts/build.sh build  # the demo runs only the command
A=./build/augscope
mkdir -p out
$A info scenes/engine_bay.json --out out/info.txt
$A augment assets/examples/draped_engine.json -n 25 --seed 0 --out out/draped_engine
# Figures of the first accepted augmentation: every objective's contribution at the step where
# the weighted cost peaked, the optimization at first/middle/last step, and all 25 on one sheet.
$A render out/draped_engine --layout objectives --aug accepted --step peak \
  --out out/draped_engine_objectives.png
$A render out/draped_engine --layout progress --aug accepted --out out/draped_engine_progress.png
$A render out/draped_engine --layout sheet --out out/draped_engine_sheet.png
$A render out/draped_engine --layout step --aug accepted --step peak --sdf-slice auto \
  --out out/draped_engine_step.png --depth out/draped_engine_step_depth.tiff \
  --mask out/draped_engine_step_mask.png --camera-json out/draped_engine_step_camera.json
$A video out/draped_engine --aug accepted --out out/draped_engine.mp4
# The paper's solver on the same 25 draws, beside the default one, with the contacts marked.
$A augment assets/examples/draped_engine.json -n 25 --seed 0 --solver paper --no-trace \
  --out out/draped_engine_paper
$A render out/draped_engine --layout compare --with out/draped_engine_paper --contacts \
  --size 640x360 --out out/draped_engine_solvers.png
$A batch assets/examples --seed 0 --out out/batch
$A export out/batch --include-rejected --force --out out/dataset.hdf5
echo "demo.sh: outputs in $(pwd)/out"
