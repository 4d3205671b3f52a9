#!/usr/bin/env bash
# Equal-time comparison of the integrators on Bitterli's scenes (issue 14): each scene at the
# size in sizes.txt, each integrator with the same wall-clock budget, then the clamped RMSE and
# the relative error of the image mean of every image against OUTDIR/SCENE/reference.exr.
#
# usage: bench/equal_time.sh PHOTONMAP SCENES_DIR OUTDIR [SECONDS]
#   SCENES_DIR is ../shared/scenes/bitterli (a scene folder with scene-v4.pbrt, and sizes.txt).
#   env SCENES="classroom coffee" (default: classroom coffee veach-bidir veach-mis water-caustic),
#   INTEGRATORS="default path" (names from the table below; default all of them),
#   REFERENCE_SPP=N: instead, render OUTDIR/SCENE/reference.exr with the path tracer at N spp
#   (issue 14 asks for at least 64 times the path tracer's samples in SECONDS), SKIP_RENDER=1:
#   only compare what is there. EXTRA="--threads 1": options added to every render.
# Prints one Markdown table row per image: scene | integrator | wall time | passes | RMSE
# clamped to [0, 1] | mean error (R, G, B).
set -u
PM=$(realpath "$1")
SCENES_DIR=$(realpath "$2")
OUT=$(mkdir -p "$3" && cd "$3" && pwd)
SECONDS_BUDGET=${4:-30}
SCENES=${SCENES:-classroom coffee veach-bidir veach-mis water-caustic}

# The integrators compared, by name. "default" is what a user gets with no options (SPPM since
# 2026-12-25; before, Jensen's photon mapper with the scene file's samples per pixel in one
# pass, repeated until the budget); the others take passes of a few samples per pixel so that
# the budget is kept. "jensen": Jensen's full mode as he
# describes it (64 gather rays looking the map up at their first hit, k = 100); "paths":
# photon-guided camera paths (one gather ray per sample that path-traces one more vertex
# before the map, k = 20).
declare -A OPTIONS=(
    [default]=""
    [jensen]="--integrator photonmap --mode full --spp 1 --gather-rays 64 --gather-bounces 0 --k 100"
    [paths]="--integrator photonmap --mode full --spp 4 --gather-rays 1 --gather-bounces 1 --k 20"
    [sppm]="--integrator sppm"
    [path]="--integrator path --spp 4"
)
ORDER="default jensen paths sppm path"
INTEGRATORS=${INTEGRATORS:-$ORDER}

size_of() { awk -v s="$1" '$1 == s {print $2, $3}' "$SCENES_DIR/sizes.txt"; }

render() {  # scene output [options...]
    local scene=$1 out=$2
    shift 2
    local w h
    read -r w h < <(size_of "$scene")
    (cd "$SCENES_DIR/$scene" && "$PM" render scene-v4.pbrt -o "$out" --width "$w" --height "$h" \
        --quiet --stats "${out%.exr}.stats.json" "$@" ${EXTRA:-}) >"${out%.exr}.log" 2>&1
}

for scene in $SCENES; do
    mkdir -p "$OUT/$scene"
    if [ -n "${REFERENCE_SPP:-}" ]; then
        render "$scene" "$OUT/$scene/reference.exr" --integrator path --spp "$REFERENCE_SPP" --passes 1 ||
            echo "$scene: reference failed, see $OUT/$scene/reference.log" >&2
        continue
    fi
    for name in $INTEGRATORS; do
        if [ -z "${SKIP_RENDER:-}" ]; then
            start=$(date +%s.%N)
            # shellcheck disable=SC2086  # the options are words
            # Seed 1: the reference's seed 0 would give the path tracer the reference's own
            # first camera samples.
            render "$scene" "$OUT/$scene/$name.exr" ${OPTIONS[$name]} --time "$SECONDS_BUDGET" --seed 1 ||
                { echo "$scene $name failed, see $OUT/$scene/$name.log" >&2; continue; }
            awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f\n", b - a}' \
                >"$OUT/$scene/$name.time"
        fi
    done
done
[ -n "${REFERENCE_SPP:-}" ] && exit 0

echo "| scene | integrator | wall time (s) | passes | clamped RMSE | mean error (R, G, B) |"
echo "| --- | --- | --- | --- | --- | --- |"
for scene in $SCENES; do
    ref="$OUT/$scene/reference.exr"
    for name in $INTEGRATORS; do
        img="$OUT/$scene/$name.exr"
        [ -f "$img" ] || continue
        t=$(cat "$OUT/$scene/$name.time" 2>/dev/null || echo "?")
        passes=$(grep -o '"passes\(_done\)\?": *[0-9]*' "$OUT/$scene/$name.stats.json" | tail -1 | grep -o '[0-9]*$')
        if [ -f "$ref" ]; then
            "$PM" compare "$img" "$ref" --json "$OUT/$scene/$name.compare.json" >/dev/null
            rmse=$(/usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print("%.4f" % d["clamped_rmse"])' "$OUT/$scene/$name.compare.json")
            mean=$(/usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(", ".join("n/a" if e is None else "%+.1f%%" % (100 * e) for e in d["mean_relative_error"]))' "$OUT/$scene/$name.compare.json")
        else
            rmse="(no reference)"
            mean=""
        fi
        echo "| $scene | $name | $t | ${passes:-?} | $rmse | $mean |"
    done
done
