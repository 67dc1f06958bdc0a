#include "accel/triangles.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "accel/leaf_tests.h"
#include "accel/mesh_packet_avx2.h"
#include "accel/rounding.h"
#include "accel/wide_avx2.h"
#include "shapes/triangle.h"

namespace lancer::accel {
namespace {

constexpr int kBlock = leaf::kBlock;
constexpr int kBlock8 = 8;

// The leaf block that answered this thread's last any-hit query on a tree, tested first by
// the next one (as the sphere walks do, accelerator.cpp): no answer changes.
struct LeafHint {
  const void* tree = nullptr;
  std::uint32_t block = 0;
};
thread_local LeafHint any_hint;

// Fills one block per leaf of `bvh` (W lanes, NaN beyond the leaf's triangles) and renumbers
// the leaves to point at their block.
template <int W, class Block>
void FillBlocks(Bvh& bvh, const std::function<void(std::size_t, float*)>& corners,
                LargeVector<Block>& blocks) {
  std::size_t leaves = 0;
  for (const BvhNode& node : bvh.nodes) leaves += node.count > 0;
  blocks.resize(leaves);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::uint32_t next = 0;
  for (BvhNode& node : bvh.nodes) {
    if (node.count == 0) continue;
    Block& block = blocks[next];
    for (int lane = 0; lane < W; ++lane) {
      float xyz[9];
      if (lane < node.count) {
        const std::uint32_t id = bvh.order[node.index + lane];
        corners(id, xyz);
        block.id[lane] = id;
      } else {
        std::fill(xyz, xyz + 9, nan);
        block.id[lane] = 0;
      }
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) block.corner[k][c][lane] = xyz[3 * k + c];
    }
    node.index = next++;
  }
}

// The geometric normal (b - a) x (c - a) of a lane's float corners, not normalised.
template <class Block>
Vec3 Normal(const Block& block, int lane) {
  const auto corner = [&](int k) {
    return Vec3{block.corner[k][0][lane], block.corner[k][1][lane], block.corner[k][2][lane]};
  };
  const Vec3 a = corner(0);
  return Cross(corner(1) - a, corner(2) - a);
}

}  // namespace

TriangleBvh::TriangleBvh(std::size_t count, const std::function<void(std::size_t, float*)>& corners,
                         const BuildOptions& options)
    : simd_(options.simd ? std::min(*options.simd, DetectedSimd()) : DefaultSimd()) {
  if (count == 0) return;
  // Leaves of one SIMD block: 4 triangles on the SSE2 path, 8 on the AVX2 one (unless asked
  // for 4).
  const bool eight = simd_ >= SimdPath::kAvx2 && options.avx2_triangle_leaf != kBlock;
  const int width = eight ? kBlock8 : kBlock;
  BuildOptions leaf_options = options;
  leaf_options.max_leaf_size = width;
  leaf_options.leaf_block = width;
  Bvh bvh = Bvh::Build(
      count,
      [&corners](std::size_t i) {
        float xyz[9];
        corners(i, xyz);
        Aabb box;
        for (int k = 0; k < 3; ++k) {
          box.lo[k] = std::min({xyz[k], xyz[3 + k], xyz[6 + k]});
          box.hi[k] = std::max({xyz[k], xyz[3 + k], xyz[6 + k]});
        }
        return box;
      },
      leaf_options);
  if (eight) {
    FillBlocks<kBlock8>(bvh, corners, blocks8_);
  } else {
    FillBlocks<kBlock>(bvh, corners, blocks_);
  }
  if (simd_ >= SimdPath::kAvx2) {
    nodes8_ = CollapseToBvh8(bvh.nodes);
  } else {
    nodes_ = CollapseToBvh4(bvh.nodes);
  }
}

std::size_t TriangleBvh::MemoryBytes() const {
  return nodes_.size() * sizeof(Bvh4Node) + nodes8_.size() * sizeof(Bvh8Node) +
         blocks_.size() * sizeof(TriangleBlock) + blocks8_.size() * sizeof(TriangleBlock8);
}

bool TriangleBvh::Intersect(const Ray& ray, double t_min, double t_max, TriangleHit* hit) const {
  if (!blocks8_.empty()) return IntersectEight(ray, t_min, t_max, hit);
  if (blocks_.empty()) return false;
  leaf::TriangleClosest triangles(blocks_.data(), ray, t_min, t_max);
  const float bound = Bound(t_max);
  if (simd_ >= SimdPath::kAvx2) {
    avx2::Closest(nodes8_.data(), ray, triangles.t_min_float, bound, triangles);
  } else {
    TraverseClosest4(nodes_.data(), SlabRay4(TraversalRay(ray), ray), triangles.t_min_float, bound,
                     triangles);
  }
  if (!triangles.found) return false;
  const TriangleBlock& block = blocks_[triangles.slot / kBlock];
  const int lane = static_cast<int>(triangles.slot % kBlock);
  *hit = {triangles.closest, block.id[lane], triangles.u, triangles.v, Normal(block, lane)};
  return true;
}

bool TriangleBvh::IntersectEight(const Ray& ray, double t_min, double t_max,
                                 TriangleHit* hit) const {
  avx2::TriangleSlotHit slot;
  if (!avx2::ClosestTriangle(nodes8_.data(), blocks8_.data(), ray, t_min, t_max, &slot))
    return false;
  const TriangleBlock8& block = blocks8_[slot.slot / kBlock8];
  const int lane = static_cast<int>(slot.slot % kBlock8);
  *hit = {slot.t, block.id[lane], slot.u, slot.v, Normal(block, lane)};
  return true;
}

bool TriangleBvh::IntersectPacket(std::span<const Ray> rays, unsigned active, double t_min,
                                  const double* t_max, TriangleHit* hits, unsigned* found) const {
  if (blocks8_.empty() || rays.empty() || rays.size() > avx2::kPacketSize) return false;
  avx2::TrianglePacket packet(rays.data(), static_cast<int>(rays.size()), active, t_min);
  std::copy(t_max, t_max + rays.size(), packet.closest);
  if (!avx2::ClosestTrianglePacket(nodes8_.data(), blocks8_.data(), packet)) return false;
  *found = packet.found;
  for (unsigned bits = packet.found; bits != 0; bits &= bits - 1) {
    const int r = __builtin_ctz(bits);
    const TriangleBlock8& block = blocks8_[packet.slot[r] / kBlock8];
    const int lane = static_cast<int>(packet.slot[r] % kBlock8);
    hits[r] = {packet.closest[r], block.id[lane], packet.u[r], packet.v[r], Normal(block, lane)};
  }
  return true;
}

bool TriangleBvh::Occluded(const Ray& ray, double t_min, double t_max) const {
  const LeafHint hint = any_hint;
  if (!blocks8_.empty()) {
    std::uint32_t block =
        hint.tree == this && hint.block < blocks8_.size() ? hint.block : avx2::kNoBlock;
    if (!avx2::AnyTriangle(nodes8_.data(), blocks8_.data(), ray, t_min, t_max, &block))
      return false;
    any_hint = {this, block};
    return true;
  }
  if (blocks_.empty()) return false;
  const leaf::TriangleAny triangles(blocks_.data(), ray, t_min, t_max);
  if (hint.tree == this && hint.block < blocks_.size() && triangles(hint.block)) return true;
  const bool hit =
      simd_ >= SimdPath::kAvx2
          ? avx2::Any(nodes8_.data(), ray, triangles.t_min_float, triangles.t_max_float, triangles)
          : TraverseAny4(nodes_.data(), SlabRay4(TraversalRay(ray), ray), triangles.t_min_float,
                         triangles.t_max_float, triangles);
  if (hit) any_hint = {this, triangles.hit_block};
  return hit;
}

}  // namespace lancer::accel
