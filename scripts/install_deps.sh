#!/usr/bin/env bash
# Installs the Debian 12 packages augscope needs. Idempotent: packages already
# present are skipped, so a second run does nothing and needs no network.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ca-certificates
  ninja-build            # the build tool scripts/build.sh configures
  libeigen3-dev          # Eigen: SE(3) math, linear algebra
  libfcl-dev             # FCL: exact point-to-mesh distance (SDF narrow band)
  libpcl-dev             # PCL: kd-trees, filters; PCD reading (in a module)
  libosmesa6-dev         # OSMesa: offscreen OpenGL 3.3 core on llvmpipe
  libopencv-dev          # OpenCV: overlays; TIFF/JPEG and the window (in modules); tests' decoding
  libassimp-dev          # assimp: OBJ/STL/PLY/DAE mesh loading
  liburdfdom-dev         # urdfdom: URDF parsing
  libtinyxml-dev         # TinyXML: the test oracle's own URDF reader (tests/common/urdf_kinematics)
  liborocos-kdl-dev      # orocos KDL: forward/inverse kinematics
  libhdf5-dev            # HDF5: the training-dataset export (augscope export)
  nlohmann-json3-dev     # nlohmann-json: scene, recording and output JSON
  zlib1g-dev             # zlib: the compact trace (trace.bin)
  libpng-dev             # libpng: the PNG figures (render/png_codec.h)
  libcli11-dev           # CLI11: command line
  libgtest-dev libgmock-dev  # GoogleTest
  libbenchmark-dev       # Google Benchmark
  libavformat-dev libavcodec-dev libswscale-dev libavutil-dev  # FFmpeg: the MP4 writer
  ffmpeg                 # ffprobe and frame extraction: the video tests
  xvfb xdotool imagemagick x11-utils  # the `view` test: virtual display, keys, window screenshots
  python3-dev pybind11-dev python3-numpy python3-pytest  # the Python package and its tests
  python3-distributed    # Dask: dataset-scale runs across worker processes or machines
  python3-h5py           # h5py: the Python dataset reader (augscope.dataset)
  clang libclang-rt-14-dev  # libFuzzer targets (clang with -fsanitize=fuzzer)
  clang-format           # the formatting check (scripts/check_format.sh) that test.sh runs first
  libjs-three            # three.js r111: the web viewer that `export-web` writes copies it
  chromium-headless-shell  # headless Chromium: the web viewer's tests (tests/cli/export_web*_test.cpp)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${#missing[@]} packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install_deps: must run as root to install packages" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get -o DPkg::Lock::Timeout=600 update -q
apt-get -o DPkg::Lock::Timeout=600 install -y -q --no-install-recommends "${missing[@]}"
