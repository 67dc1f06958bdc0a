#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace lancer::accel {

// The instruction sets the BVH walks are compiled for. The build targets baseline x86-64
// (SSE2, no -march flags); the AVX2 kernels (wide_avx2.cpp: 8-wide trees) are compiled for
// AVX2 alone, the AVX-512 one (packet_avx512.cpp: 16-ray packets) for AVX-512 F/BW/DQ/VL,
// and each only runs where the processor has it. The paths are ordered: each runs every walk
// of the one below where it has nothing better (kAvx512 walks the AVX2 8-wide trees, single
// rays and shadow rays as kAvx2 does). Every path gives the same answers, so images are
// byte-identical whichever runs.
enum class SimdPath : std::uint8_t { kSse2, kAvx2, kAvx512 };

// The widest path this processor runs (cpuid and, for AVX-512, xgetbv: the system must save
// the ZMM and mask registers), asked once.
SimdPath DetectedSimd();

// The path accelerators use unless told otherwise, chosen once per process: LANCER_SIMD=sse2,
// avx2 or avx512 forces one (the widest of it and DetectedSimd() the processor has: avx512
// falls back to avx2, then sse2); unset or any other value: DetectedSimd().
SimdPath DefaultSimd();
// DefaultSimd()'s rule, for a processor whose widest path is `detected`: the forced path if
// it has it, else the widest it has below it; unforced, `detected`.
SimdPath ChooseSimd(std::optional<SimdPath> forced, SimdPath detected);

// Whether LANCER_SIMD names a path (then DefaultSimd() is that one, and nothing else chooses).
bool SimdForced();

// Whether packets of rays may be walked together (Accelerator::IntersectPacket, and the groups
// of Accelerator::IntersectGroup): false when LANCER_PACKETS=off (asked once per process), else
// true.
bool PacketsEnabled();

// "sse2", "avx2", "avx512".
const char* SimdName(SimdPath path);
// The path of a name SimdName gives, or nothing.
std::optional<SimdPath> ParseSimd(std::string_view name);

}  // namespace lancer::accel
