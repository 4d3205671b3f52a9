#!/usr/bin/env bash
# What CI runs (.ci/run): installs what the build needs, then
#   1. the whole test suite in Release (build/),
#   2. the test suite in Debug under AddressSanitizer, LeakSanitizer and
#      UndefinedBehaviorSanitizer (CMakePresets.json "asan", build-asan/),
#   3. the test suite under ThreadSanitizer (CMakePresets.json "tsan", build-tsan/),
#   the sanitizer stages without the heavy statistical tests (Release only: CMakePresets.json),
# each building only the test binary and the CLI it runs, then the MPI build's tests, then
# clang-tidy on src/ (scripts/tidy.sh, any finding fails). Prints each stage's time.
# docs/reliability.md ("Sanitizers and CI") says what each stage checks and how long it takes.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
start=$SECONDS
stage() {  # stage NAME COMMAND...: runs it and prints how long it took
    local name="$1" t=$SECONDS
    shift
    "$@"
    echo "test.sh: $name took $((SECONDS - t)) s"
}

bash scripts/install-deps.sh
stage "release build" bash -c "cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null &&
    cmake --build build -j $jobs --target photonmap_tests"
stage "release tests" ctest --test-dir build --output-on-failure -j "$jobs"

stage "asan build" bash -c "cmake --preset asan > /dev/null && cmake --build --preset asan -j $jobs"
stage "asan tests" ctest --preset asan -j "$jobs"

stage "tsan build" bash -c "cmake --preset tsan > /dev/null &&
    cmake --build --preset tsan -j $jobs --target photonmap_tests photonmap"
stage "tsan tests" ctest --preset tsan -j "$jobs"

bash scripts/test-mpi.sh  # the MPI build and its tests (docs/distributed.md)

stage "clang-tidy" bash scripts/tidy.sh  # src/ stays clean (.clang-tidy)

echo "test.sh: all stages took $((SECONDS - start)) s"
