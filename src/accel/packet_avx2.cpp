// The sphere walk of a packet of up to eight rays (packet_spheres_avx2.h, which says why its
// hits are the single-ray walks'), compiled for AVX2 as wide_avx2.cpp is (and nothing more: not
// FMA, so that no multiply-add is contracted and every float operation rounds as in the
// single-ray walks). Every header is included before the target switch, for the reason given in
// wide_avx2.cpp, but packet_spheres_avx2.h and those it includes (functions of this file's own);
// only this file's own functions are AVX2.
#include "accel/packet_avx2.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "accel/bvh.h"
#include "accel/leaf_tests.h"
#include "accel/rounding.h"
#include "accel/target.h"
#include "shapes/sphere.h"

LANCER_TARGET_BEGIN("avx2")

#include "accel/packet_spheres_avx2.h"

namespace lancer::accel::avx2 {

static_assert(Lanes8::kFloats == kPacketSize);

bool ClosestPacket(const Bvh8Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   SpherePacket& packet) {
  return ClosestWith<Lanes8>(nodes, blocks, ids, packet);
}

bool ClosestPacket(const Bvh4Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   SpherePacket& packet) {
  return ClosestWith<Lanes8>(nodes, blocks, ids, packet);
}

}  // namespace lancer::accel::avx2

LANCER_TARGET_END
