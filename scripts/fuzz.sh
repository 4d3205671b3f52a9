#!/usr/bin/env bash
# Runs one libFuzzer target for a given time: scripts/fuzz.sh TARGET SECONDS
#   TARGET: ply, pbrt, pbrt_scene, scene_json, obj or checkpoint (fuzz/<TARGET>_fuzz.cpp)
# Builds the fuzz project (fuzz/CMakeLists.txt, clang) into $FUZZ_BUILD (default build-fuzz)
# if needed, fuzzes with the seeds of fuzz/corpus/TARGET and the dictionary fuzz/TARGET.dict
# (pbrt's for pbrt_scene),
# collects new inputs in $FUZZ_BUILD/corpus-TARGET and writes crashes, leaks and timeouts to
# $FUZZ_BUILD/findings-TARGET/. One job, one worker, nice'd: the machine is shared. Different
# targets may run at the same time once their binaries are built.
# Prints the executions and the findings; exits 1 when there are findings.
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 TARGET SECONDS   (TARGET: ply pbrt pbrt_scene scene_json obj checkpoint)" >&2
  exit 2
fi
target=$1 seconds=$2
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD:-$root/build-fuzz}
[ -f "$root/fuzz/${target}_fuzz.cpp" ] || { echo "error: no fuzz target '$target'" >&2; exit 2; }
command -v clang++ >/dev/null || { echo "error: clang++ not found (scripts/install-deps.sh)" >&2; exit 1; }

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root/fuzz" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
# The lock: two targets started together would otherwise build the shared library at once.
flock "$build/.build.lock" nice -n 10 cmake --build "$build" --target "${target}_fuzz" -j2

# pbrt_scene (the whole parser) shares the seeds and dictionary of pbrt (its front end).
seeds=$target
[ "$target" = pbrt_scene ] && seeds=pbrt
corpus=$build/corpus-$target findings=$build/findings-$target
rm -rf "$findings"  # what an earlier run found is in its log; this run reports its own
mkdir -p "$corpus" "$findings"
# -jobs=1 -workers=1 runs the fuzzer in one child process whose output goes to fuzz-0.log in
# the working directory, hence a directory of its own per target (two targets may run at once).
run=$build/run-$target
mkdir -p "$run"
cd "$run"
log=$run/fuzz-0.log
rm -f "$log"
# -timeout: a single input taking 10 s is a hang; -rss_limit_mb: a memory blow-up is a finding.
set +e
start=$(date +%s)
nice -n 10 "$build/${target}_fuzz" -jobs=1 -workers=1 -max_total_time="$seconds" -timeout=10 \
  -rss_limit_mb=2048 -max_len=4096 -dict="$root/fuzz/$seeds.dict" \
  -artifact_prefix="$findings/" -print_final_stats=1 "$corpus" "$root/fuzz/corpus/$seeds" \
  >"$build/fuzz-$target.driver.log" 2>&1
rc=$?
elapsed=$(($(date +%s) - start))
[ -f "$log" ] && mv "$log" "$build/fuzz-$target.log"
log=$build/fuzz-$target.log
set -e
execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
echo "$target: ${execs:-?} executions in ${elapsed} s (of ${seconds} s asked; a finding stops the run), exit $rc, corpus $(ls "$corpus" | wc -l) files (log: $log)"
found=$(ls "$findings")
if [ -n "$found" ]; then
  echo "findings in $findings:"
  echo "$found"
  grep -m3 -E 'ERROR|SUMMARY|terminate|uncaught' "$log" || true
  exit 1
fi
[ $rc -eq 0 ] || { tail -20 "$log"; exit 1; }
echo "no findings"
