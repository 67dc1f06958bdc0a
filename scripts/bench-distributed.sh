#!/usr/bin/env bash
# Distributed rendering benchmark: 2 MPI ranks x 1 thread against 1 rank x 1 thread, on this
# machine, for a still cut into tiles and for an animation. `make bench` runs it after
# scripts/bench.sh; docs/performance.md and docs/distributed.md hold its figures.
#
#   scripts/bench-distributed.sh     # BUILD=build/release RUNS=5
#
# Each case is run RUNS times, the configurations alternating (so that a burst of load from
# elsewhere hits both); the wall clock of each whole command is taken, mpirun's start-up
# included, and the median of the runs is reported. The baseline is the same mpirun with one
# rank; the plain single-process `lancer` is shown too, with 1 thread and with 2: 2 threads
# in one process is what this machine's two cores can give two workers at best, the ceiling
# of 2 ranks (its vCPUs need not be equal: measure each with `taskset -c N`). Every output is compared byte for byte
# with the single-process render. Writes only under $BUILD/bench-distributed.
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
BUILD=${BUILD:-build/release}
RUNS=${RUNS:-5}
LANCER=$ROOT/$BUILD/lancer
WORK=$ROOT/$BUILD/bench-distributed
SCENE=$ROOT/examples/orrery-animation.scn
MPIRUN=(mpirun --allow-run-as-root --oversubscribe --bind-to none)
command -v mpirun >/dev/null || { echo "error: mpirun is missing (scripts/install-deps.sh)" >&2; exit 1; }
[ -x "$LANCER" ] || { echo "error: build $LANCER first (make build)" >&2; exit 1; }
rm -rf "$WORK"
mkdir -p "$WORK"

STILL=(render "$SCENE" --clock 0.3 --width 1920 --height 1080 --spp 32 --threads 1 --quiet)
ANIMATION=(render "$SCENE" --frames 48 --width 480 --height 270 --spp 16 --threads 1 --quiet)

# Runs a command, prints its wall-clock seconds; appends the CPU seconds (user + system, of it
# and every process it waited for: mpirun's ranks) to $CPU_LOG when set.
seconds() {
  /usr/bin/time -f '%e %U %S' -o "$WORK/.time" "$@" >/dev/null 2>"$WORK/.stderr" ||
    { cat "$WORK/.stderr" >&2; exit 1; }
  [ -z "${CPU_LOG:-}" ] || awk '{ printf "%.3f\n", $2 + $3 }' "$WORK/.time" >>"$CPU_LOG"
  awk '{ printf "%.3f\n", $1 }' "$WORK/.time"
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# case NAME OUTPUT-SUFFIX ARGS...: fills $WORK/NAME.{alone,threads,one,two}
run_case() {
  local name=$1 output=$2
  shift 2
  local args=("$@")
  for run in $(seq 1 "$RUNS"); do
    rm -rf "$WORK/$name"-*
    seconds "$LANCER" "${args[@]}" -o "$WORK/$name-alone$output" >>"$WORK/$name.alone"
    seconds "$LANCER" "${args[@]}" --threads 2 -o "$WORK/$name-threads$output" >>"$WORK/$name.threads"
    CPU_LOG=$WORK/$name.one-cpu seconds "${MPIRUN[@]}" -np 1 "$LANCER" "${args[@]}" -o "$WORK/$name-one$output" >>"$WORK/$name.one"
    CPU_LOG=$WORK/$name.two-cpu seconds "${MPIRUN[@]}" -np 2 "$LANCER" "${args[@]}" -o "$WORK/$name-two$output" >>"$WORK/$name.two"
    diff -r "$WORK/$name-alone${output%%/*}" "$WORK/$name-two${output%%/*}" >/dev/null ||
      { echo "error: $name: 2 ranks differ from one process" >&2; exit 1; }
    echo "  $name run $run: alone $(tail -1 "$WORK/$name.alone") s, 2 threads $(tail -1 "$WORK/$name.threads") s, 1 rank $(tail -1 "$WORK/$name.one") s, 2 ranks $(tail -1 "$WORK/$name.two") s"
  done
}

echo "load before: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
run_case still .png "${STILL[@]}"
run_case animation /f-%02d.png "${ANIMATION[@]}"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
printf '%-10s %8s %10s %8s %8s %15s %16s %16s\n' case alone "2 threads" "1 rank" "2 ranks" "1 rank/2 ranks" "ceiling (1t/2t)" "CPU 1 / 2 ranks"
for name in still animation; do
  alone=$(median <"$WORK/$name.alone")
  threads=$(median <"$WORK/$name.threads")
  one=$(median <"$WORK/$name.one")
  two=$(median <"$WORK/$name.two")
  cpu="$(median <"$WORK/$name.one-cpu")/$(median <"$WORK/$name.two-cpu") s"
  printf '%-10s %7.2fs %9.2fs %7.2fs %7.2fs %14.2fx %15.2fx %16s\n' "$name" "$alone" "$threads" "$one" "$two" \
    "$(awk -v a="$one" -v b="$two" 'BEGIN { print a / b }')" "$(awk -v a="$alone" -v b="$threads" 'BEGIN { print a / b }')" "$cpu"
done
echo "min-max of the runs: $(for f in still.alone still.threads still.one still.two animation.alone animation.threads animation.one animation.two; do printf '%s %s-%s  ' "$f" "$(sort -g "$WORK/$f" | head -1)" "$(sort -g "$WORK/$f" | tail -1)"; done)"
echo "(medians of $RUNS runs, wall clock of the whole command including mpirun's start-up;"
echo " still: 1920x1080, 32 spp, in tiles; animation: 48 frames of 480x270, 16 spp; 1 thread per rank;"
echo " CPU: user + system seconds of all the ranks, the work done whatever the machine's load)"

# The inputs of the scaling model of docs/distributed.md, one run each (MODEL=0 skips them).
[ "${MODEL:-1}" = 1 ] || exit 0
echo
echo "Scaling model inputs (1 thread; load now: $(cut -d' ' -f1-3 /proc/loadavg)):"
json() { sed -n 's/.*"'"$1"'":\([0-9.e+-]*\).*/\1/p' "$2"; }
# The cost of a pixel-sample and of writing a 4K PNG: the orrery at 3840x2160, 1 spp.
"$LANCER" render "$SCENE" --clock 0.3 --width 3840 --height 2160 --spp 1 --threads 1 --quiet \
  --stats=json -o "$WORK/model-4k.png" >"$WORK/model-4k.json"
# The cost of a frame besides its pixels: evaluating the scene at its clock and building the BVH.
"$LANCER" render "$SCENE" --clock 0.3 --width 16 --height 16 --spp 1 --threads 1 --quiet \
  --stats=json -o "$WORK/model-tiny.png" >"$WORK/model-tiny.json"
render=$(json render_seconds "$WORK/model-4k.json")
write=$(json write_seconds "$WORK/model-4k.json")
load=$(json load_seconds "$WORK/model-tiny.json")
build=$(json build_seconds "$WORK/model-tiny.json")
awk -v r="$render" -v w="$write" -v l="$load" -v b="$build" 'BEGIN {
  printf "  pixel-sample  %.3f us  (3840x2160 x 1 spp rendered in %.2f s)\n", r / (3840 * 2160) * 1e6, r
  printf "  4K PNG write  %.3f s   (24.9 MB of pixels)\n", w
  printf "  frame set-up  %.4f s   (evaluate %.4f s + BVH %.4f s)\n", l + b, l, b }'
# What gathering costs: a 4K frame with nothing to draw (a background) on 1 process, then on
# 2 and 3 ranks, where it arrives as tiles; the difference is rank 0 receiving 24.9 MB.
printf 'put light intensity 1 end\n' >"$WORK/empty.scn"
EMPTY=(render "$WORK/empty.scn" --width 3840 --height 2160 --spp 1 --threads 1 --quiet)
for run in 1 2 3; do
  seconds "$LANCER" "${EMPTY[@]}" -o "$WORK/empty-alone.png" >>"$WORK/empty.alone"
  seconds "${MPIRUN[@]}" -np 1 "$LANCER" "${EMPTY[@]}" -o "$WORK/empty-one.png" >>"$WORK/empty.one"
  seconds "${MPIRUN[@]}" -np 3 "$LANCER" "${EMPTY[@]}" -o "$WORK/empty-three.png" >>"$WORK/empty.three"
done
echo "  empty 4K frame: alone $(median <"$WORK/empty.alone") s, 1 rank $(median <"$WORK/empty.one") s," \
  "3 ranks $(median <"$WORK/empty.three") s (medians of 3)"
# What rank 0 spends on a frame besides its pixels: 2000 frames of 8x8 (each written, renamed
# and synced), alone and on 3 ranks.
FRAMES=(render "$WORK/empty.scn" --frames 2000 --width 8 --height 8 --spp 1 --threads 1 --quiet)
echo "  2000 frames of 8x8: alone $(seconds "$LANCER" "${FRAMES[@]}" -o "$WORK/tiny1/f-%04d.png") s," \
  "3 ranks $(seconds "${MPIRUN[@]}" -np 3 "$LANCER" "${FRAMES[@]}" -o "$WORK/tiny3/f-%04d.png") s"
