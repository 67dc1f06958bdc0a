#!/bin/sh
# The binary is built for baseline x86-64; only the AVX2 walks (lancer::accel::avx2, in
# src/accel/wide_avx2.cpp) may hold AVX instructions, or a processor without AVX would crash
# in code it was promised it could run (e.g. an inline function of a header whose out-of-line
# copy the linker took from the AVX2 file). Disassembles BINARY and fails when a function
# outside that namespace holds a VEX-encoded instruction (every one of them is spelt v…: vmovaps,
# vaddsd, vpxor…, none of SSE's is), naming each such function.
#
#   baseline_has_no_avx_test.sh BINARY
set -eu
binary=$1
command -v objdump >/dev/null || { echo "objdump is missing (Debian: binutils)" >&2; exit 1; }
objdump -d --no-show-raw-insn -C "$binary" | awk '
  /^[0-9a-f]+ <.*>:$/ { name = substr($0, index($0, "<") + 1); sub(/>:$/, "", name); next }
  NF >= 2 && $2 ~ /^v[a-z0-9]+$/ {
    if (name ~ /lancer::accel::avx2::/) { avx2[name] = 1; next }
    if (!(name in bad)) { bad[name] = $2; order[++n] = name }
  }
  END {
    kernels = 0
    for (k in avx2) ++kernels
    if (kernels == 0) { print "no AVX2 walk found in the binary (lancer::accel::avx2)"; exit 1 }
    for (i = 1; i <= n; ++i) print "AVX instruction " bad[order[i]] " outside the AVX2 walks, in: " order[i]
    if (n > 0) exit 1
    print kernels " AVX2 functions, all in lancer::accel::avx2; no AVX elsewhere"
  }'
