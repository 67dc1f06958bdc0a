#pragma once

// The 8-wide walks, compiled for AVX2 (wide_avx2.cpp); call them only where DetectedSimd()
// is kAvx2. Each runs a leaf test of leaf_tests.h over a tree of CollapseToBvh8 and leaves
// its result in the leaf object, as the 4-wide walks of bvh.h do.

#include "accel/bvh.h"
#include "accel/leaf_tests.h"
#include "accel/triangles.h"
#include "geometry/ray.h"

namespace lancer::accel::avx2 {

// The closest sphere hit with t in (t_min, t_max) but the one in block slot skip_slot (or
// none: kNoSurface), as leaf::SphereClosest finds it; false when there is none. The leaf test
// is made here, where the walk keeps it in registers.
struct SphereSlotHit {
  double t = kNoHit;
  std::uint32_t slot = 0;  // block * 4 + lane
};
bool ClosestSphere(const Bvh8Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   const Ray& ray, const TraversalRay& traversal, double t_min, double t_max,
                   std::uint32_t skip_slot, SphereSlotHit* hit);
// ClosestSphere for up to eight rays at once (count, 1..8), walked as a group: bit r of *found
// and hits[r] are ClosestSphere's answer for rays[r] with t_max[r] and skip_slots[r] (null: no
// slot skipped), to the last bit.
void ClosestSpheres(const Bvh8Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                    const Ray* rays, int count, double t_min, const double* t_max,
                    const std::uint32_t* skip_slots, SphereSlotHit* hits, unsigned* found);
// ClosestSpheres without a tree, for a few blocks: every sphere of blocks[0, block_count) (a
// lane whose radius is NaN holds none) tested for up to eight rays at once, the rays in the
// lanes of leaf::SphereCandidates' float test (the same operations for each ray and sphere,
// so the same candidates), each candidate decided in double as leaf::SphereClosest decides:
// the same answers as ClosestSphere's. skip_slots: each ray's, or null.
void ClosestFewSpheres(const SphereBlock* blocks, std::uint32_t block_count,
                       const std::uint32_t* ids, const Ray* rays, int count, double t_min,
                       const double* t_max, const std::uint32_t* skip_slots, SphereSlotHit* hits,
                       unsigned* found);
// The triangle walks take the double ray: their slab tests measure from SlabOrigins (bvh.h).
void Closest(const Bvh8Node* nodes, const Ray& ray, float t_min, float t_max,
             leaf::TriangleClosest& leaf);
// Whether a leaf test returns true.
bool Any(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
         const leaf::SphereAny& leaf);
bool Any(const Bvh8Node* nodes, const Ray& ray, float t_min, float t_max,
         const leaf::TriangleAny& leaf);

// The triangle walks of a TriangleBvh's AVX2 tree: 8-wide nodes over 8-triangle leaves
// (blocks), each leaf tested 8 wide in float, its candidates decided in double as on the SSE2
// path (leaf::TriangleClosest, leaf::TriangleAny), so both give the same answers.
struct TriangleSlotHit {
  double t = kNoHit;
  std::uint32_t slot = 0;  // block * 8 + lane
  double u = 0, v = 0;
};
// The closest hit with t in (t_min, t_max), or false.
bool ClosestTriangle(const Bvh8Node* nodes, const TriangleBlock8* blocks, const Ray& ray,
                     double t_min, double t_max, TriangleSlotHit* hit);
inline constexpr std::uint32_t kNoBlock = ~0u;
// Whether any triangle is hit with t in (t_min, t_max). *block: in, a block to test first (or
// kNoBlock); out, when true, the block hit.
bool AnyTriangle(const Bvh8Node* nodes, const TriangleBlock8* blocks, const Ray& ray, double t_min,
                 double t_max, std::uint32_t* block);

}  // namespace lancer::accel::avx2
