#include "accel/simd.h"

#include <cpuid.h>

#include <algorithm>
#include <cstdlib>

namespace lancer::accel {

namespace {

// XCR0, the state components the system saves on a context switch (XGETBV 0), or 0 without
// XSAVE enabled by the system (OSXSAVE, cpuid 1 ecx bit 27).
std::uint64_t EnabledState() {
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (__get_cpuid(1, &eax, &ebx, &ecx, &edx) == 0 || (ecx & bit_OSXSAVE) == 0) return 0;
  unsigned lo = 0, hi = 0;
  __asm__("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  return (static_cast<std::uint64_t>(hi) << 32) | lo;
}

// AVX-512 F, BW, DQ and VL (cpuid 7.0 ebx), and the system saving the SSE, AVX, mask, ZMM0-15
// upper halves and ZMM16-31 state (XCR0 bits 1, 2, 5, 6, 7): without them the first AVX-512
// instruction faults or its registers are lost on a context switch.
bool HasAvx512() {
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (__get_cpuid_count(7, 0, &eax, &ebx, &ecx, &edx) == 0) return false;
  const unsigned features = bit_AVX512F | bit_AVX512BW | bit_AVX512DQ | bit_AVX512VL;
  constexpr std::uint64_t kZmmState = 0b1110'0110;
  return (ebx & features) == features && (EnabledState() & kZmmState) == kZmmState;
}

}  // namespace

SimdPath DetectedSimd() {
  // libgcc's cpuid also checks that the system saves the YMM registers (XGETBV).
  static const SimdPath detected = !__builtin_cpu_supports("avx2") ? SimdPath::kSse2
                                   : HasAvx512()                   ? SimdPath::kAvx512
                                                                   : SimdPath::kAvx2;
  return detected;
}

namespace {

std::optional<SimdPath> Forced() {
  static const std::optional<SimdPath> forced = [] {
    const char* name = std::getenv("LANCER_SIMD");
    return name != nullptr ? ParseSimd(name) : std::nullopt;
  }();
  return forced;
}

}  // namespace

SimdPath ChooseSimd(std::optional<SimdPath> forced, SimdPath detected) {
  return forced ? std::min(*forced, detected) : detected;
}

SimdPath DefaultSimd() { return ChooseSimd(Forced(), DetectedSimd()); }

bool SimdForced() { return Forced().has_value(); }

bool PacketsEnabled() {
  static const bool enabled = [] {
    const char* value = std::getenv("LANCER_PACKETS");
    return value == nullptr || std::string_view(value) != "off";
  }();
  return enabled;
}

const char* SimdName(SimdPath path) {
  switch (path) {
    case SimdPath::kAvx512:
      return "avx512";
    case SimdPath::kAvx2:
      return "avx2";
    case SimdPath::kSse2:
      break;
  }
  return "sse2";
}

std::optional<SimdPath> ParseSimd(std::string_view name) {
  if (name == "sse2") return SimdPath::kSse2;
  if (name == "avx2") return SimdPath::kAvx2;
  if (name == "avx512") return SimdPath::kAvx512;
  return std::nullopt;
}

}  // namespace lancer::accel
