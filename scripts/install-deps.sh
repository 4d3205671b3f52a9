#!/usr/bin/env bash
# Installs the Debian 12 packages photonmap needs to build, test and benchmark.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libembree-dev libtbb-dev nlohmann-json3-dev libcli11-dev libtinyobjloader-dev
  libopenexr-dev libstb-dev libgtest-dev libgmock-dev libbenchmark-dev libnanoflann-dev libfmt-dev
  libnanovdb-dev zlib1g-dev libblosc-dev  # pbrt's "nanovdb" media (src/io/nanovdb_grid.h)
  clang libclang-rt-14-dev  # the libFuzzer targets (fuzz/, scripts/fuzz.sh)
  libopenmpi-dev openmpi-bin  # the optional MPI build (-DPHOTONMAP_MPI=ON, docs/distributed.md)
  clang-tidy  # the static checks (.clang-tidy, scripts/tidy.sh)
  # The Python module (python/, docs/python.md) and its tests, for Debian's /usr/bin/python3
  python3 python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
