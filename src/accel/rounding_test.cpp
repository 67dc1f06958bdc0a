#include "accel/rounding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace lancer::accel {
namespace {

// The definitions, from the library: the largest float <= v, the smallest float >= v.
float ReferenceDown(double v) {
  const float f = static_cast<float>(v);
  return f > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

float ReferenceUp(double v) {
  const float f = static_cast<float>(v);
  return f < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

float FromBits(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

std::uint32_t Bits(float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return bits;
}

// Doubles at and around a float: itself, the doubles next to it, a quarter, half and three
// quarters of the way to the floats on either side (where the conversion rounds each way and
// to even), and far past it.
std::vector<double> Around(float f) {
  const double d = f;
  const float up = std::nextafter(f, std::numeric_limits<float>::infinity());
  const float down = std::nextafter(f, -std::numeric_limits<float>::infinity());
  std::vector<double> values = {d, std::nextafter(d, 1e300), std::nextafter(d, -1e300)};
  for (const float other : {up, down}) {
    if (!std::isfinite(other)) continue;
    const double gap = static_cast<double>(other) - d;
    for (const double share : {0.25, 0.5, 0.75}) values.push_back(d + gap * share);
  }
  return values;
}

void ExpectSameBits(float got, float want, double v) {
  if (std::isnan(want)) {
    EXPECT_TRUE(std::isnan(got)) << v;
  } else {
    EXPECT_EQ(Bits(got), Bits(want)) << std::hexfloat << v << ": " << got << " against " << want;
  }
}

TEST(Rounding, RoundDownAndUpAreTheNearestFloatsOnEachSide) {
  // Every 4099th bit pattern (both signs, zeros, denormals, the largest floats), and the
  // patterns next to the special ones.
  std::vector<std::uint32_t> patterns;
  for (std::uint64_t bits = 0; bits <= 0xffffffffu; bits += 4099)
    patterns.push_back(static_cast<std::uint32_t>(bits));
  for (const std::uint32_t special :
       {0x00000000u, 0x00000001u, 0x00000002u, 0x007fffffu, 0x00800000u, 0x3f800000u, 0x7f7fffffu,
        0x7f800000u, 0x80000000u, 0x80000001u, 0x807fffffu, 0x80800000u, 0xbf800000u, 0xff7fffffu,
        0xff800000u, 0x7fc00000u})
    patterns.push_back(special);
  int compared = 0;
  for (const std::uint32_t bits : patterns) {
    const float f = FromBits(bits);
    if (std::isnan(f)) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      EXPECT_TRUE(std::isnan(RoundDown(nan)));
      EXPECT_TRUE(std::isnan(RoundUp(nan)));
      continue;
    }
    for (const double v : Around(f)) {
      ExpectSameBits(RoundDown(v), ReferenceDown(v), v);
      ExpectSameBits(RoundUp(v), ReferenceUp(v), v);
      ++compared;
    }
  }
  EXPECT_GT(compared, 8'000'000);
}

TEST(Rounding, BeyondTheFloatsAndAtZero) {
  const double huge = 1e300, tiny = 1e-300;
  const float infinity = std::numeric_limits<float>::infinity();
  const float largest = std::numeric_limits<float>::max();
  const float denormal = std::numeric_limits<float>::denorm_min();
  EXPECT_EQ(RoundUp(huge), infinity);
  EXPECT_EQ(RoundDown(huge), largest);
  EXPECT_EQ(RoundDown(-huge), -infinity);
  EXPECT_EQ(RoundUp(-huge), -largest);
  EXPECT_EQ(RoundUp(tiny), denormal);
  EXPECT_EQ(Bits(RoundDown(tiny)), Bits(0.0f));
  EXPECT_EQ(RoundDown(-tiny), -denormal);
  EXPECT_EQ(Bits(RoundUp(-tiny)), Bits(-0.0f));
  EXPECT_EQ(Bits(RoundUp(0.0)), Bits(0.0f));
  EXPECT_EQ(Bits(RoundDown(-0.0)), Bits(-0.0f));
  EXPECT_EQ(RoundUp(std::numeric_limits<double>::infinity()), infinity);
  EXPECT_EQ(RoundDown(-std::numeric_limits<double>::infinity()), -infinity);
  EXPECT_EQ(Bound(1.0 + 1e-12), std::nextafter(1.0f, 2.0f));
  EXPECT_EQ(Bound(1.0), 1.0f);
}

}  // namespace
}  // namespace lancer::accel
