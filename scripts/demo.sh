#!/usr/bin/env bash
# Sets up everything (Debian packages), builds, and runs the main job on the bundled engine-bay
# scene. Outputs go to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh build
mkdir -p out
./build/app/augscope info scenes/engine_bay.json --out out/info.txt
echo "demo.sh: outputs in $(pwd)/out"
