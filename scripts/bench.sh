#!/usr/bin/env bash
# End-to-end benchmarks of Lancer against POV-Ray 3.7 and Embree 3; `make bench` runs this.
#
#   scripts/bench.sh            # BUILD=build/release RUNS=5 WIDTH=800 HEIGHT=600 THREADS=2 DEPTH=5
#
# 1. installs povray (Debian package) if it is missing, with apt-get as root or through sudo;
# 2. builds Lancer in Release into $BUILD;
# 3. writes the comparison scenes into $BUILD/e2e (bench/e2e/grid_scene: 10^3, 10^5, 10^6
#    spheres + floor + light, as .scn and .pov; Annex A is examples/annex-a.scn and its
#    hand translation bench/e2e/annex-a.pov);
# 4. renders each with both, WIDTHxHEIGHT, THREADS threads, 1 sample per pixel (POV-Ray: -A,
#    File_Gamma=1.0), the same reflection depth (POV-Ray: max_trace_level DEPTH + 1), RUNS
#    times each, alternating; wall clock (to the microsecond) and peak RSS of each whole
#    command (bench/e2e/run_timed);
#    the median of the runs is reported;
# 5. compares the images pixel by pixel (bench/e2e/image_compare, tolerance ±4 levels);
# 6. prints the table, then 1 vs THREADS threads, render time at 10^6 over 10^3, the mesh
#    scenes (a 10^6-triangle OBJ; 10^4 instances of a 10^5-triangle one against one copy: peak
#    RSS), embree_compare (spheres: the BVH alone and the whole path of Render, ambient-only,
#    against rtcIntersect1 and against rtcIntersect16, Embree's 16-ray packets of 4x4 pixels;
#    then the 10^6-triangle mesh, one ray at a time and the whole path; both again at 1 spp),
#    simd_bench (the SSE2 and AVX2 walks; mesh rays one by one against packets; the AVX2 8-ray
#    sphere packets against the AVX-512 16-ray ones; shadow rays one by one against packets; a
#    few spheres walked or tested block by block),
#    render_bench TileBands (a frame with its tiles row after row against in bands), image_bench
#    (PNG writing) and the front-end benchmark (the loop's arithmetic as programs
#    against the tree walk).
#
# Everything it writes is under $BUILD/e2e (the 10^6 scene is ~90 MB; never commit it). The
# full log, with every run, is $BUILD/e2e/bench.log. Takes ~7 minutes on 2 cores (RUNS=5).
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
BUILD=${BUILD:-build/release}
RUNS=${RUNS:-5}
WIDTH=${WIDTH:-800}
HEIGHT=${HEIGHT:-600}
THREADS=${THREADS:-2}
DEPTH=${DEPTH:-5}
TOLERANCE=4
WORK=$BUILD/e2e

say() { printf '%s\n' "$*" | tee -a "$WORK/bench.log"; }
log() { printf '%s\n' "$*" >>"$WORK/bench.log"; }

# --- 1. The peers, only if missing: POV-Ray and Embree 3 (benchmark-only) --------------------
missing=""
command -v povray >/dev/null 2>&1 || missing="$missing povray"
dpkg-query -W -f='${Status}' libembree-dev 2>/dev/null | grep -q "ok installed" ||
  missing="$missing libembree-dev"
if [ -n "$missing" ]; then
  echo "installing the missing Debian packages:$missing"
  if [ "$(id -u)" -eq 0 ]; then
    apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y $missing
  elif command -v sudo >/dev/null 2>&1; then
    sudo apt-get update && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y $missing
  else
    echo "error:$missing not installed and neither root nor sudo is available" >&2
    exit 1
  fi
fi
for tool in jq bc; do
  command -v "$tool" >/dev/null 2>&1 || { echo "error: '$tool' is needed (Debian: jq, bc)" >&2; exit 1; }
done

# --- 2. Release build ------------------------------------------------------------------------
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" --target lancer grid_scene image_compare run_timed frontend_bench icosphere_obj simd_bench image_bench render_bench >/dev/null
# embree_compare exists only when Embree 3 was found.
cmake --build "$BUILD" --target embree_compare >/dev/null 2>&1 || true
LANCER=$BUILD/lancer
BENCH=$BUILD/bench

mkdir -p "$WORK"
: >"$WORK/bench.log"
say "# Lancer $(git rev-parse --short HEAD 2>/dev/null || echo '?') vs $(povray --version 2>&1 | grep -m1 POV-Ray)"
say "# $(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')), $(free -m | awk '/Mem:/ {print $2}') MiB; load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
say "# ${WIDTH}x${HEIGHT}, $THREADS threads, 1 sample per pixel, depth $DEPTH (POV-Ray max_trace_level $((DEPTH + 1))), median of $RUNS runs"

# --- 3. Scenes -------------------------------------------------------------------------------
cp bench/e2e/annex-a.pov "$WORK/annex-a.pov"
cp examples/annex-a.scn "$WORK/annex-a.scn"
for n in 1000 100000 1000000; do
  "$BENCH/grid_scene" "$n" "$WORK/grid-$n"
done
SCENES=(annex-a grid-1000 grid-100000 grid-1000000)
# The scene files (~100 MB) written back to disk now, not while the renders run: Lancer syncs
# its image before it returns, and that sync would wait for them.
sync

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

# The wall clock of a command to the microsecond and its peak RSS in KiB (bench/e2e/run_timed:
# fork, exec, wait4; /usr/bin/time rounds the wall to 10 ms, a twentieth of a 0.2 s render):
# sets $timed to "wall rss_kb".
timed() {
  "$BENCH/run_timed" "$WORK/time.txt" "$@"
  timed=$(cat "$WORK/time.txt")
}

# lancer_run SCENE THREADS TAG: one timed render; appends "wall rss_kb json" to $WORK/TAG.runs.
lancer_run() {
  local scene=$1 threads=$2 tag=$3
  timed "$LANCER" render "$WORK/$scene.scn" -o "$WORK/$scene.lancer.png" --width "$WIDTH" \
    --height "$HEIGHT" --spp 1 --threads "$threads" --depth "$DEPTH" --stats=json --quiet \
    >"$WORK/stats.json"
  local json
  json=$(tail -n 1 "$WORK/stats.json")
  echo "$timed $json" >>"$WORK/$tag.runs"
  log "lancer $scene threads=$threads: $timed $json"
}

pov_run() {
  local scene=$1
  timed povray "+I$WORK/$scene.pov" "+O$WORK/$scene.pov.png" +FN "+W$WIDTH" "+H$HEIGHT" -A \
    "+WT$THREADS" -D File_Gamma=1.0 "Declare=Depth=$DEPTH" >"$WORK/$scene.povray.log" 2>&1
  echo "$timed" >>"$WORK/$scene.pov.runs"
  log "povray $scene: $timed"
}

# field FILE COLUMN|JSONKEY: the median of a column (1 wall, 2 rss KB) or of a --stats key.
field() {
  local file=$1 key=$2
  if [[ $key =~ ^[0-9]+$ ]]; then
    awk -v c="$key" '{print $c}' "$file" | median
  else
    cut -d' ' -f3- "$file" | jq -r ".$key" | median
  fi
}

# best FILE JSONKEY: the smallest value of a --stats key over the runs.
best() { cut -d' ' -f3- "$1" | jq -r ".$2" | sort -g | head -n 1; }

# --- 4, 5. Both renderers, then the pixels -------------------------------------------------
rm -f "$WORK"/*.runs
# Round by round, each round every scene once (Lancer, then POV-Ray): a scene's runs are spread
# over the whole section, not taken back to back, so that a phase of the shared machine (on the
# VM of docs/performance.md the second core's speed changes by the minute) slows one run of each
# scene, which the median drops, rather than every run of one scene.
for ((run = 0; run < RUNS; ++run)); do
  for scene in "${SCENES[@]}"; do
    lancer_run "$scene" "$THREADS" "$scene.lancer"
    pov_run "$scene"
  done
done
for scene in "${SCENES[@]}"; do
  "$BENCH/image_compare" "$WORK/$scene.lancer.png" "$WORK/$scene.pov.png" \
    --tolerance "$TOLERANCE" --diff "$WORK/$scene.diff.png" >"$WORK/$scene.compare"
  log "compare $scene: $(cat "$WORK/$scene.compare")"
done

# --- 6. The table ----------------------------------------------------------------------------
say ""
say "## Lancer vs POV-Ray 3.7, end to end (wall clock of the whole command, loading included)"
say ""
say "| scene | POV-Ray wall | Lancer wall | ratio | POV-Ray peak | Lancer peak | Lancer load / build / render / write | pixels within ±$TOLERANCE | identical | off by 1 | max diff |"
say "|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|"
for scene in "${SCENES[@]}"; do
  pw=$(field "$WORK/$scene.pov.runs" 1)
  lw=$(field "$WORK/$scene.lancer.runs" 1)
  pm=$(field "$WORK/$scene.pov.runs" 2)
  lm=$(field "$WORK/$scene.lancer.runs" 2)
  phases=$(printf '%.3f / %.3f / %.3f / %.3f s' "$(field "$WORK/$scene.lancer.runs" load_seconds)" \
    "$(field "$WORK/$scene.lancer.runs" build_seconds)" "$(field "$WORK/$scene.lancer.runs" render_seconds)" \
    "$(field "$WORK/$scene.lancer.runs" write_seconds)")
  read -r _ _ _ identical _ _ within _ worst _ one <"$WORK/$scene.compare"
  say "$(printf '| %s | %.3f s | %.3f s | %.1fx | %.0f MiB | %.0f MiB | %s | %s | %s | %s | %s |' \
    "$scene" "$pw" "$lw" "$(echo "$pw / $lw" | bc -l)" "$(echo "$pm / 1024" | bc -l)" \
    "$(echo "$lm / 1024" | bc -l)" "$phases" "$within" "$identical" "$one" "$worst")"
done

say ""
say "## Lancer render phase, 1 vs $THREADS threads ($RUNS runs each; best = least disturbed by other load)"
say ""
say "| scene | 1 thread median | $THREADS threads median | speed-up | 1 thread best | $THREADS threads best | speed-up |"
say "|---|---:|---:|---:|---:|---:|---:|"
for scene in grid-1000 grid-1000000; do
  for ((run = 0; run < RUNS; ++run)); do lancer_run "$scene" 1 "$scene.lancer1"; done
  r1=$(field "$WORK/$scene.lancer1.runs" render_seconds)
  rn=$(field "$WORK/$scene.lancer.runs" render_seconds)
  b1=$(best "$WORK/$scene.lancer1.runs" render_seconds)
  bn=$(best "$WORK/$scene.lancer.runs" render_seconds)
  say "$(printf '| %s | %.3f s | %.3f s | %.2fx | %.3f s | %.3f s | %.2fx |' "$scene" "$r1" "$rn" \
    "$(echo "$r1 / $rn" | bc -l)" "$b1" "$bn" "$(echo "$b1 / $bn" | bc -l)")"
done

r3=$(field "$WORK/grid-1000.lancer.runs" render_seconds)
r6=$(field "$WORK/grid-1000000.lancer.runs" render_seconds)
say ""
say "$(printf 'render time 10^6 / 10^3 spheres (%d threads): %.3f s / %.3f s = %.2fx' "$THREADS" "$r6" "$r3" "$(echo "$r6 / $r3" | bc -l)")"
g6=$WORK/grid-1000000.lancer.runs
say "$(printf 'loading the 10^6 file (%s MB): %.3f s (best %.3f s); BVH build 10^6: %.3f s (best %.3f s); peak RSS of the 10^6 run: %.0f MiB' \
  "$(($(stat -c %s "$WORK/grid-1000000.scn") / 1000000))" "$(field "$g6" load_seconds)" "$(best "$g6" load_seconds)" \
  "$(field "$g6" build_seconds)" "$(best "$g6" build_seconds)" "$(echo "$(field "$g6" 2) / 1024" | bc -l)")"

# A 'for' loop making 10^6 spheres (the loop of frontend_bench's BM_LoadLoopSpheres): its
# load_seconds, the image 8x8 so that the load is most of the run.
cat >"$WORK/loop-1000000.scn" <<'SCN'
camera angle 0.8 end
for i = 0 to 999999
  put sphere center (i - floor(i / 100) * 100) * 0.01, (floor(i / 100) - floor(i / 10000) * 100) * 0.01, 3 + floor(i / 10000) * 0.01 radius 0.004 kd 0.9 ks 0.1 phong 10 color 40 + (i - floor(i / 3) * 3) * 100, 40, 40 end
end
SCN
# On $THREADS threads (its later iterations on the second, lang/interpreter_parallel.cpp) and,
# alternated, on one: the baseline in the same run.
: >"$WORK/loop.runs"
: >"$WORK/loop1.runs"
for ((run = 0; run < RUNS; ++run)); do
  for tag in loop loop1; do
    threads=$THREADS
    [[ $tag == loop ]] || threads=1
    "$LANCER" render "$WORK/loop-1000000.scn" -o "$WORK/loop.png" --width 8 --height 8 --spp 1 \
      --threads "$threads" --stats=json --quiet 2>/dev/null | tail -n 1 | sed 's/^/0 0 /' >>"$WORK/$tag.runs"
  done
done
say "$(printf 'loading a for loop of 10^6 spheres: %.3f s (best %.3f s); on one thread %.3f s (best %.3f s)' \
  "$(field "$WORK/loop.runs" load_seconds)" "$(best "$WORK/loop.runs" load_seconds)" \
  "$(field "$WORK/loop1.runs" load_seconds)" "$(best "$WORK/loop1.runs" load_seconds)")"

say ""
# --- Meshes: a 10^6-triangle OBJ end to end; 10^4 instances of a 10^5-triangle mesh ------------
# The OBJ files are written by icosphere_obj (a geodesic sphere of 20 n^2 triangles).
mesh_scene() {  # mesh_scene NAME OBJ COPIES_PER_SIDE: COPIES^2 instances, 3 apart, at z = 400
  local side=$3
  {
    echo "put light rotation -0.6, 0, 0.4 intensity 0.8 end"
    if [ "$side" -eq 1 ]; then
      echo "put translate mesh file \"$2\" end by 0, 0, 2.2 end"
    else
      echo "for i = 0 to $((side - 1)) for j = 0 to $((side - 1))"
      echo "  put translate mesh file \"$2\" color 200, 150, 100 end by 3 * i - 150, 3 * j - 150, 400 end"
      echo "end end"
    fi
  } >"$WORK/$1.scn"
}
"$BENCH/icosphere_obj" 224 "$WORK/ico-1m.obj" >/dev/null
"$BENCH/icosphere_obj" 71 "$WORK/ico-100k.obj" >/dev/null
mesh_scene mesh-1m ico-1m.obj 1
mesh_scene mesh-100k-x1 ico-100k.obj 1
mesh_scene mesh-100k-x10000 ico-100k.obj 100
say ""
say "## Meshes (lancer render, ${WIDTH}x${HEIGHT}, $THREADS threads, median of $RUNS runs)"
say ""
say "| scene | triangles | instances | wall | load (OBJ read) / build / render | peak RSS |"
say "|---|---:|---:|---:|---|---:|"
for scene in mesh-1m mesh-100k-x1 mesh-100k-x10000; do
  rm -f "$WORK/$scene.lancer.runs"
  for ((run = 0; run < RUNS; ++run)); do lancer_run "$scene" "$THREADS" "$scene.lancer"; done
  case $scene in mesh-1m) tris=1003520 copies=1 ;; mesh-100k-x1) tris=100820 copies=1 ;; *) tris=100820 copies=10000 ;; esac
  say "$(printf '| %s | %d | %d | %.2f s | %.3f / %.3f / %.3f s | %.1f MiB |' "$scene" "$tris" "$copies" \
    "$(field "$WORK/$scene.lancer.runs" 1)" "$(field "$WORK/$scene.lancer.runs" load_seconds)" \
    "$(field "$WORK/$scene.lancer.runs" build_seconds)" "$(field "$WORK/$scene.lancer.runs" render_seconds)" \
    "$(echo "$(field "$WORK/$scene.lancer.runs" 2) / 1024" | bc -l)")"
done
one=$(field "$WORK/mesh-100k-x1.lancer.runs" 2)
many=$(field "$WORK/mesh-100k-x10000.lancer.runs" 2)
bound=$(echo "2 * $one + 64 * 10000 / 1024" | bc -l)
say ""
say "$(printf 'peak RSS, 10^4 instances: %.1f MiB; bound 2 x one copy (%.1f MiB) + 64 B x 10^4 = %.1f MiB: %s' \
  "$(echo "$many / 1024" | bc -l)" "$(echo "$one / 1024" | bc -l)" "$(echo "$bound / 1024" | bc -l)" \
  "$(if (($(echo "$many <= $bound" | bc -l))); then echo met; else echo MISSED; fi)")"

say ""
if [ -x "$BENCH/embree_compare" ]; then
  say "## embree_compare (primary rays, closest hit; the whole path at 16 spp)"
  "$BENCH/embree_compare" 2>&1 | tee -a "$WORK/bench.log"
  say ""
  say "## embree_compare --spp 1 (the whole path on exactly Embree's rays: one per pixel centre; spheres, then the mesh)"
  "$BENCH/embree_compare" --spp 1 2>&1 | tee -a "$WORK/bench.log"
else
  say "embree_compare is not built (Embree 3 not found: install libembree-dev)"
fi

say ""
say "## simd_bench (the BVH walks on each path, one thread: sse2 = /0, avx2 = /1; PacketWidth: avx2 8-ray packets = /0, avx512 16-ray = /1; ShadowPackets: shadow rays one by one = /0, in packets = /1; MirrorRays: mirror rays testing their own surface = /0, skipping it (Leaving) = /1; MirrorGroups: the mirror rays of 4x2 pixel blocks, each walking the sphere tree alone = /0, as a group = /1; ShadowRays: shadow rays toward a light at infinity through the sphere tree = /0, through the grid across the light = /1; PrepareDirection: that grid's build; FewSpheres: a few spheres, the 4-wide walk = /N/0, every block = /N/1; Each: scattered rays eight at a time, mirror = /0, shadow = /1, one by one = /*/0, together = /*/1, the 10^3 grid over a floor = /*/*/0, Annex A's shapes = /*/*/1; RoundUp: the float bound after a hit with a branch = /0, without = /1, roundings independent = /*/0, chained = /*/1)"
"$BENCH/simd_bench" --benchmark_min_time=0.5 --benchmark_filter='Primary|Mesh|PacketWidth|ShadowPackets|MirrorRays|MirrorGroups|ShadowRays|PrepareDirection|FewSpheres|Each|RoundUp' 2>&1 | grep -v '^\*\*\*' | tee -a "$WORK/bench.log"

say ""
say "## render_bench TileBands (a frame of the grid layout, one thread: its tiles row after row = /N/1, in bands of four rows column by column = /N/4)"
"$BENCH/render_bench" --benchmark_filter=TileBands --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true 2>&1 | grep -v '^\*\*\*' | tee -a "$WORK/bench.log"

say ""
say "## image_bench (writing an 800x600 PNG: the run-length compression, rle:1, against level 3, rle:0; EncodePng on 1 thread against 2)"
"$BENCH/image_bench" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>&1 | grep -v '^\*\*\*' | tee -a "$WORK/bench.log"

say ""
say "## frontend_bench"
"$BENCH/frontend_bench" --benchmark_min_time=0.5 2>&1 | grep -v '^\*\*\*' | tee -a "$WORK/bench.log"
say ""
say "# load average after: $(cut -d' ' -f1-3 /proc/loadavg); images and diffs in $WORK (*.lancer.png, *.pov.png, *.diff.png)"
