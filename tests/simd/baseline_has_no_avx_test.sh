#!/bin/sh
# The binary is built for baseline x86-64; only the AVX2 and AVX-512 walks (lancer::accel::avx2,
# in src/accel/wide_avx2.cpp and packet_avx2.cpp, and lancer::accel::avx512, in
# src/accel/packet_avx512.cpp) may hold AVX instructions, or a processor without AVX would crash
# in code it was promised it could run (e.g. an inline function of a header whose out-of-line
# copy the linker took from the AVX2 file). Disassembles BINARY and fails when a function
# outside those namespaces holds a VEX- or EVEX-encoded instruction (every one of them is spelt
# v…: vmovaps, vaddsd, vpxor…, none of SSE's is), naming each such function; and when any
# function holds a fused multiply-add (vfmadd…, vfmsub…, vfnmadd…, vfnmsub…): AVX-512 brings
# FMA, and a contracted multiply-add rounds once where the other walks round twice, so the
# AVX-512 walk would no longer give the same hits (packet_avx512.cpp is built with
# -ffp-contract=off).
#
#   baseline_has_no_avx_test.sh BINARY
set -eu
binary=$1
command -v objdump >/dev/null || { echo "objdump is missing (Debian: binutils)" >&2; exit 1; }
objdump -d --no-show-raw-insn -C "$binary" | awk '
  /^[0-9a-f]+ <.*>:$/ { name = substr($0, index($0, "<") + 1); sub(/>:$/, "", name); next }
  NF >= 2 && $2 ~ /^vf(n?)m(add|sub)/ {
    if (!(name in fused)) { fused[name] = $2; fused_order[++f] = name }
  }
  NF >= 2 && $2 ~ /^v[a-z0-9]+$/ {
    if (name ~ /lancer::accel::avx2::/) { avx2[name] = 1; next }
    if (name ~ /lancer::accel::avx512::/) { avx512[name] = 1; next }
    if (!(name in bad)) { bad[name] = $2; order[++n] = name }
  }
  END {
    kernels = 0
    for (k in avx2) ++kernels
    if (kernels == 0) { print "no AVX2 walk found in the binary (lancer::accel::avx2)"; exit 1 }
    wide = 0
    for (k in avx512) ++wide
    if (wide == 0) { print "no AVX-512 walk found in the binary (lancer::accel::avx512)"; exit 1 }
    for (i = 1; i <= n; ++i) print "AVX instruction " bad[order[i]] " outside the AVX2 and AVX-512 walks, in: " order[i]
    for (i = 1; i <= f; ++i) print "fused multiply-add " fused[fused_order[i]] " in: " fused_order[i]
    if (n > 0 || f > 0) exit 1
    print kernels " AVX2 functions, " wide " AVX-512 functions, no AVX elsewhere, no fused multiply-add"
  }'
