#include "geometry/noise.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

namespace lancer {
namespace {

// A fixed permutation of 0..255, drawn once by a SplitMix64-driven Fisher-Yates shuffle, so
// that every run and every machine sees the same noise.
std::array<std::uint8_t, 512> MakePermutation() {
  std::array<std::uint8_t, 512> table{};
  for (int i = 0; i < 256; ++i) table[i] = static_cast<std::uint8_t>(i);
  std::uint64_t state = 0x4C414E434552ull;  // "LANCER"
  for (int i = 255; i > 0; --i) {
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    std::swap(table[i], table[z % (i + 1)]);
  }
  for (int i = 0; i < 256; ++i) table[256 + i] = table[i];
  return table;
}

const std::array<std::uint8_t, 512>& Permutation() {
  static const std::array<std::uint8_t, 512> table = MakePermutation();
  return table;
}

double Fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
double Lerp(double t, double a, double b) { return a + t * (b - a); }

// The dot product of the offset (x, y, z) with one of 12 edge directions of a cube.
double Gradient(int hash, double x, double y, double z) {
  const int h = hash & 15;
  const double u = h < 8 ? x : y;
  const double v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
  return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

}  // namespace

double PerlinNoise(const Vec3& p) {
  const std::array<std::uint8_t, 512>& perm = Permutation();
  const double fx = std::floor(p.x), fy = std::floor(p.y), fz = std::floor(p.z);
  const int X = static_cast<int>(static_cast<long long>(fx) & 255);
  const int Y = static_cast<int>(static_cast<long long>(fy) & 255);
  const int Z = static_cast<int>(static_cast<long long>(fz) & 255);
  const double x = p.x - fx, y = p.y - fy, z = p.z - fz;
  const double u = Fade(x), v = Fade(y), w = Fade(z);
  const int A = perm[X] + Y, AA = perm[A] + Z, AB = perm[A + 1] + Z;
  const int B = perm[X + 1] + Y, BA = perm[B] + Z, BB = perm[B + 1] + Z;
  return Lerp(
      w,
      Lerp(v, Lerp(u, Gradient(perm[AA], x, y, z), Gradient(perm[BA], x - 1, y, z)),
           Lerp(u, Gradient(perm[AB], x, y - 1, z), Gradient(perm[BB], x - 1, y - 1, z))),
      Lerp(v, Lerp(u, Gradient(perm[AA + 1], x, y, z - 1), Gradient(perm[BA + 1], x - 1, y, z - 1)),
           Lerp(u, Gradient(perm[AB + 1], x, y - 1, z - 1),
                Gradient(perm[BB + 1], x - 1, y - 1, z - 1))));
}

}  // namespace lancer
