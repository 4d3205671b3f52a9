#!/usr/bin/env bash
# Runs clang-tidy 14 with the committed .clang-tidy on every source file under src/ (their
# headers under src/ through HeaderFilterRegex). It configures build-tidy/ (TIDY_BUILD overrides)
# for its compile_commands.json only: nothing is compiled. Exits non-zero on any finding.
# Extra arguments go to run-clang-tidy (e.g. a regex naming the files to check).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${TIDY_BUILD:-build-tidy}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    -DPHOTONMAP_BUILD_TESTS=OFF -DPHOTONMAP_BUILD_BENCH=OFF > /dev/null
jobs=$(( $(nproc) < 2 ? $(nproc) : 2 ))
files=("$@")
[ ${#files[@]} -gt 0 ] || files=("$PWD/src/")
run-clang-tidy-14 -quiet -p "$build" -j "$jobs" "${files[@]}"
