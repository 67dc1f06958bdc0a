#pragma once

// The 8-wide walks, compiled for AVX2 (wide_avx2.cpp); call them only where DetectedSimd()
// is kAvx2. Each runs a leaf test of leaf_tests.h over a tree of CollapseToBvh8 and leaves
// its result in the leaf object, as the 4-wide walks of bvh.h do.

#include "accel/bvh.h"
#include "accel/leaf_tests.h"
#include "accel/triangles.h"
#include "geometry/ray.h"

namespace lancer::accel::avx2 {

// Closest hit in (t_min, t_max) (float bounds, rounded outward by the caller).
void Closest(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
             leaf::SphereClosest& leaf);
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
