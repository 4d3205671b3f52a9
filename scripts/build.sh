#!/usr/bin/env bash
# Installs the Debian packages (scripts/install-deps.sh) and builds photonmap in Release into
# build/. Extra arguments go to CMake's configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" > /dev/null
cmake --build build -j "$(nproc)"
