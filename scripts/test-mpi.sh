#!/usr/bin/env bash
# The MPI build (-DPHOTONMAP_MPI=ON, docs/distributed.md) and its tests: photonmap's renders on
# 2 and 3 ranks under mpirun, and ranks made to fail. Builds only what those tests need, in
# build-mpi-ci/. Open MPI comes with scripts/install-deps.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-mpi-ci -DCMAKE_BUILD_TYPE=Release -DPHOTONMAP_MPI=ON \
  -DPHOTONMAP_BUILD_BENCH=OFF > /dev/null
cmake --build build-mpi-ci -j "$(nproc)" \
  --target photonmap photonmap_mpi_tests photonmap_mpi_fault_tests
ctest --test-dir build-mpi-ci -L mpi --output-on-failure
