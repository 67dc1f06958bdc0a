#pragma once

// The target regions of the SIMD kernel files. A kernel file includes every header it needs
// first, then opens its region with LANCER_TARGET_BEGIN("avx2") and closes it with
// LANCER_TARGET_END at its end: only the functions defined in between are compiled for that
// instruction set (wide_avx2.cpp says why the headers must come first). GCC's pragma; clang
// (the fuzz build) spells it as an attribute applied to each function.

#define LANCER_PRAGMA(text) _Pragma(#text)

#if defined(__clang__)
#define LANCER_TARGET_BEGIN(isa) \
  LANCER_PRAGMA(clang attribute push(__attribute__((target(isa))), apply_to = function))
#define LANCER_TARGET_END LANCER_PRAGMA(clang attribute pop)
#else
#define LANCER_TARGET_BEGIN(isa) LANCER_PRAGMA(GCC push_options) LANCER_PRAGMA(GCC target(isa))
#define LANCER_TARGET_END LANCER_PRAGMA(GCC pop_options)
#endif
