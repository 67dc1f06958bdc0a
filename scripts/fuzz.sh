#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UndefinedBehaviorSanitizer) and
# runs each for SECONDS (default 60) on a corpus seeded with the project's scenes.
#   scripts/fuzz.sh [SECONDS]
# Crashes are written to build/fuzz/findings/; each one becomes a scene in
# tests/scenes/invalid (or valid) with the diagnostic it must give.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
LANCER_WITH_FUZZ=1 ./scripts/install-deps.sh
cmake --preset fuzz >/dev/null
cmake --build build/fuzz --target front_end_fuzz render_fuzz
mkdir -p build/fuzz/findings
for target in front_end_fuzz render_fuzz; do
  corpus="build/fuzz/corpus/$target"
  mkdir -p "$corpus"
  cp tests/scenes/valid/*.scn tests/scenes/invalid/*.scn examples/*.scn stdlib/*.scn "$corpus"/
  echo "fuzzing $target for ${seconds}s"
  ./build/fuzz/fuzz/"$target" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix=build/fuzz/findings/"$target"- -print_final_stats=1 "$corpus" 2>&1 |
    grep -E '^(stat::|Done|==|SUMMARY)' || true
  if ls build/fuzz/findings/"$target"-* >/dev/null 2>&1; then
    echo "$target found a problem: see build/fuzz/findings/" >&2
    exit 1
  fi
done
