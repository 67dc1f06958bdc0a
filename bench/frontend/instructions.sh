#!/usr/bin/env bash
# The front end's work in instructions (valgrind --tool=callgrind), for one or more lancer
# binaries side by side: deterministic where wall time on a shared machine is not. Each count
# is `lancer check FILE` minus `lancer check` of an empty file (the program's start: dynamic
# linking), so it is what frontend_bench times: lex + parse + check + evaluate.
#
#   bench/frontend/instructions.sh BASELINE_LANCER [OTHER_LANCER...]
#
# The files: 50,000 flat spheres (one `put sphere … end` a line), a 50,000-deep recursion, and
# a `for` loop putting 100,000 spheres (only for binaries that know `for`).
set -euo pipefail
command -v valgrind >/dev/null || { echo "valgrind is needed (apt-get install valgrind)" >&2; exit 2; }
[ $# -ge 1 ] || { sed -n 2,10p "$0" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
: >"$work/empty.scn"
awk 'BEGIN {
  srand(1); print "put light rotation 0,0,0 intensity 1 end";
  for (i = 0; i < 50000; i++)
    printf "put sphere center %.3f, %.3f, %.3f radius 0.5 color 200, 100, 50 end\n",
           rand() * 200 - 100, rand() * 200 - 100, 50 + rand() * 150 }' >"$work/flat.scn"
cat >"$work/recursive.scn" <<'SCN'
put light rotation 0, 0, 0 intensity 1 end
proc row(entier n)
  if n > 0 then
    put sphere center n * 0.01, 0, 10 radius 0.5 color 200, 100, 50 end
    row(n - 1)
  end
end
row(50000)
SCN
cat >"$work/for.scn" <<'SCN'
ambient 0.2
camera distance 1 angle 0.8 end
put light intensity 0.8 end
for i = 0 to 99999
  put sphere center (i - floor(i / 100) * 100) * 0.01, (floor(i / 100) - floor(i / 10000) * 100) * 0.01, 3 + floor(i / 10000) * 0.01 radius 0.004 kd 0.9 ks 0.1 phong 10 color 40 + (i - floor(i / 3) * 3) * 100, 40, 40 end
end
SCN
count() {  # instructions of `$1 check $2`
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$1" check "$2" 2>&1 >/dev/null |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
declare -A base
printf '%-10s %-40s %14s %9s\n' file binary instructions ratio
for file in flat recursive for; do
  first=1
  for binary in "$@"; do
    start=$(count "$binary" "$work/empty.scn")
    if ! "$binary" check "$work/$file.scn" >/dev/null 2>&1; then
      printf '%-10s %-40s %14s\n' "$file" "$binary" "(does not load)"
      continue
    fi
    n=$(($(count "$binary" "$work/$file.scn") - start))
    [ $first = 1 ] && base[$file]=$n && first=0
    printf '%-10s %-40s %14d %9s\n' "$file" "$binary" "$n" \
      "$(awk -v a="$n" -v b="${base[$file]}" 'BEGIN { printf "%.3f", a / b }')"
  done
done
