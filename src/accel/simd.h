#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace lancer::accel {

// The instruction sets the BVH walks are compiled for. The build targets baseline x86-64
// (SSE2, no -march flags); the AVX2 kernels (wide_avx2.cpp: 8-wide trees) are compiled for
// AVX2 alone and only run where the processor has it. Every path gives the same answers, so
// images are byte-identical whichever runs.
enum class SimdPath : std::uint8_t { kSse2, kAvx2 };

// The widest path this processor runs (cpuid, asked once).
SimdPath DetectedSimd();

// The path accelerators use unless told otherwise, chosen once per process: LANCER_SIMD=sse2
// or avx2 forces one (avx2 only where the processor has it: else sse2); unset or any other
// value: DetectedSimd().
SimdPath DefaultSimd();

// Whether LANCER_SIMD names a path (then DefaultSimd() is that one, and nothing else chooses).
bool SimdForced();

// Whether packets of rays may be walked together (Accelerator::IntersectPacket): false when
// LANCER_PACKETS=off (asked once per process), else true.
bool PacketsEnabled();

// "sse2", "avx2".
const char* SimdName(SimdPath path);
// The path of a name SimdName gives, or nothing.
std::optional<SimdPath> ParseSimd(std::string_view name);

}  // namespace lancer::accel
