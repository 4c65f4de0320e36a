#!/usr/bin/env bash
# Installs every Debian package gprmap needs to build, test and run. Safe to run twice:
# packages that are already installed are skipped, and apt is only called when something is missing.
set -euo pipefail

# The one list of packages. Keep it sorted by purpose; add new dependencies here only.
PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git
  # core
  libeigen3-dev nlohmann-json3-dev libspdlog-dev libfmt-dev libcli11-dev
  # io
  libhdf5-dev hdf5-tools libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  # proc
  libfftw3-dev
  # tests, benchmarks and fuzzers (clang's libFuzzer runtime)
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev
  # networks: libtorch (CPU) and the BLAS it should pick up as libblas.so.3 (27x faster matmuls)
  libtorch-dev libopenblas0-pthread
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
