#include "accel/simd.h"

#include <algorithm>
#include <cstdlib>

namespace lancer::accel {

SimdPath DetectedSimd() {
  // libgcc's cpuid also checks that the system saves the YMM registers (XGETBV).
  static const SimdPath detected =
      __builtin_cpu_supports("avx2") ? SimdPath::kAvx2 : SimdPath::kSse2;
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

SimdPath DefaultSimd() {
  const std::optional<SimdPath> forced = Forced();
  return forced ? std::min(*forced, DetectedSimd()) : DetectedSimd();
}

bool SimdForced() { return Forced().has_value(); }

bool PacketsEnabled() {
  static const bool enabled = [] {
    const char* value = std::getenv("LANCER_PACKETS");
    return value == nullptr || std::string_view(value) != "off";
  }();
  return enabled;
}

const char* SimdName(SimdPath path) { return path == SimdPath::kAvx2 ? "avx2" : "sse2"; }

std::optional<SimdPath> ParseSimd(std::string_view name) {
  if (name == "sse2") return SimdPath::kSse2;
  if (name == "avx2") return SimdPath::kAvx2;
  return std::nullopt;
}

}  // namespace lancer::accel
