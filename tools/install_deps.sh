#!/usr/bin/env bash
# Installs every Debian package gprmap needs to build, test and run. Safe to run twice:
# packages that are already installed are skipped, and apt is only called when something is missing.
set -euo pipefail

# The one list of packages. Keep it sorted by purpose; add new dependencies here only.
PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git
  # core
  libeigen3-dev nlohmann-json3-dev libspdlog-dev libfmt-dev libcli11-dev zlib1g-dev
  # io
  libhdf5-dev hdf5-tools libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  # proc
  libfftw3-dev
  # tests, benchmarks and fuzzers (clang's libFuzzer runtime)
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev
  # networks: libtorch (CPU) and the BLAS it should pick up as libblas.so.3 (27x faster matmuls)
  libtorch-dev libopenblas0-pthread
  # survey and tiles: projections, tile files and their validators (vdb_print, OctoMap's tools)
  libgeographiclib-dev geographiclib-tools libopenvdb-dev libopenvdb-tools liboctomap-dev octomap-tools
  libboost-iostreams-dev libtbb-dev libblosc-dev
  # complete: PCL (Euclidean clustering and RANSAC for the primitive-fitting baseline, k-d trees)
  libpcl-dev
  # localize: FAISS (the approximate nearest-neighbour index over a tile's descriptors)
  libfaiss-dev
  # export: Draco (and its command-line tools); GDAL for GeoJSON and GeoPackage (ogrinfo checks them)
  libdraco-dev draco libgdal-dev gdal-bin
  # export tests: a headless browser that loads the 3D Tiles export in CesiumJS
  chromium
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node.js (for the draco3d decoder the export tests run) counts as present when `node` and `npm`
# work, whichever package brought them.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
else
  echo "install_deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

# JavaScript the export tests run, pinned, beside the checkout in .cache/node (git-ignored): the
# reference Draco decoder (npm's draco3d) decodes our .drc files, the Khronos glTF-Validator
# (gltf-validator) checks our .glb tiles, and CesiumJS (cesium, its prebuilt browser files) driven
# in Debian's Chromium by playwright-core loads the 3D Tiles export, and vis.gl's LAS reader
# (@loaders.gl/las) reads the LAS export. No install scripts run (nothing
# is downloaded but the packages).
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
NODE_PREFIX="$ROOT/.cache/node"
for package in draco3d@1.5.7 gltf-validator@2.0.0-dev.3.10 cesium@1.148.0 playwright-core@1.66.1 \
  @loaders.gl/las@4.5.1; do
  name="${package%@*}"  # a scoped name keeps its leading @
  version="${package##*@}"
  if ! grep -q "\"version\": *\"$version\"" "$NODE_PREFIX/node_modules/$name/package.json" 2>/dev/null; then
    echo "install_deps: installing $package (npm) into $NODE_PREFIX"
    mkdir -p "$NODE_PREFIX"
    npm install --prefix "$NODE_PREFIX" --no-audit --no-fund --loglevel=error --ignore-scripts \
      --omit=dev "$package"
  fi
done

