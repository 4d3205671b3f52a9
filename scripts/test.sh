#!/usr/bin/env bash
# Builds photonmap (installing what it needs) and runs the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
bash scripts/test-mpi.sh  # the MPI build and its tests (docs/distributed.md)
