#pragma once

// The 8-wide walks, compiled for AVX2 (wide_avx2.cpp); call them only where DetectedSimd()
// is kAvx2. Each runs a leaf test of leaf_tests.h over a tree of CollapseToBvh8 and leaves
// its result in the leaf object, as the 4-wide walks of bvh.h do.

#include "accel/bvh.h"
#include "accel/leaf_tests.h"

namespace lancer::accel::avx2 {

// Closest hit in (t_min, t_max) (float bounds, rounded outward by the caller).
void Closest(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
             leaf::SphereClosest& leaf);
void Closest(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
             leaf::TriangleClosest& leaf);
// Whether a leaf test returns true.
bool Any(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
         const leaf::SphereAny& leaf);
bool Any(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
         const leaf::TriangleAny& leaf);

}  // namespace lancer::accel::avx2
