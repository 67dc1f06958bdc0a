#!/usr/bin/env bash
# Two lancer binaries read the repository's scenes alike: `lancer check --dump` (the evaluated
# scene, docs/language.md "The scene dump") and every diagnostic, byte for byte, on each
# examples/*.scn, tests/scenes/valid/*.scn and tests/scenes/invalid/*.scn (run from the
# repository's root). Prints the files that differ; exit status 1 when any does.
#
#   bench/frontend/same_dumps.sh OLD_LANCER NEW_LANCER
set -uo pipefail
[ $# -eq 2 ] || { sed -n 2,7p "$0" >&2; exit 2; }
old=$1 new=$2 differ=0 compared=0
for scene in examples/*.scn tests/scenes/valid/*.scn tests/scenes/invalid/*.scn; do
  a=$("$old" check --dump --color=never "$scene" 2>&1; echo "exit $?")
  b=$("$new" check --dump --color=never "$scene" 2>&1; echo "exit $?")
  compared=$((compared + 1))
  if [ "$a" != "$b" ]; then
    echo "differs: $scene"
    diff <(echo "$a") <(echo "$b") | head -20
    differ=1
  fi
done
echo "$compared scenes compared, $([ $differ = 0 ] && echo "all identical" || echo "some differ")"
exit $differ
