// The 8-wide BVH walks, compiled for AVX2 (and nothing more: not FMA, so that no multiply-add
// is contracted and every float operation rounds as in the SSE2 walks).
//
// Every header is included before the target switch: the inline functions they define (the
// leaf tests, the vector maths, the standard library) stay baseline x86-64 wherever the linker
// takes their out-of-line copies from, and are inlined into the AVX2 walks below, which is
// allowed (a subset of the caller's instruction set). Only what is defined after the pragma is
// AVX2: this file's own functions, all in an anonymous namespace but the four entry points.
#include "accel/wide_avx2.h"

#include <immintrin.h>

#include <cstdint>
#include <limits>

#include "accel/bvh.h"
#include "accel/leaf_tests.h"

// GCC's pragma; clang (the fuzz build) spells it as an attribute applied to each function.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif

namespace lancer::accel::avx2 {
namespace {

// A ray broadcast to eight lanes, with the rows of Bvh8Node::bounds holding the near and far
// planes along each axis.
struct TraversalRay8 {
  __m256 origin[3];
  __m256 inverse_direction[3];
  int near_row[3];
  int far_row[3];

  explicit TraversalRay8(const TraversalRay& ray) {
    for (int k = 0; k < 3; ++k) {
      origin[k] = _mm256_set1_ps(ray.origin[k]);
      inverse_direction[k] = _mm256_set1_ps(ray.inverse_direction[k]);
      const bool negative = ray.near_offset[k] >= 16;
      near_row[k] = (negative ? 3 : 0) + k;
      far_row[k] = (negative ? 0 : 3) + k;
    }
  }
};

// ChildEntries (bvh.h) for eight children: the same float operations lane by lane.
[[gnu::always_inline]] inline int ChildEntries8(const Bvh8Node& node, const TraversalRay8& ray,
                                                __m256 t_min, __m256 t_max, __m256* entries) {
  constexpr float kWiden = kSlabWiden;
  auto distance = [&](int row, int k) {
    return _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(node.bounds[row]), ray.origin[k]),
                         ray.inverse_direction[k]);
  };
  const __m256 x0 = distance(ray.near_row[0], 0), x1 = distance(ray.far_row[0], 0);
  const __m256 y0 = distance(ray.near_row[1], 1), y1 = distance(ray.far_row[1], 1);
  const __m256 z0 = distance(ray.near_row[2], 2), z1 = distance(ray.far_row[2], 2);
  const __m256 entry = _mm256_max_ps(_mm256_max_ps(x0, y0), _mm256_max_ps(z0, t_min));
  const __m256 exit = _mm256_mul_ps(_mm256_min_ps(_mm256_min_ps(x1, y1), _mm256_min_ps(z1, t_max)),
                                    _mm256_set1_ps(kWiden));
  *entries = entry;
  return _mm256_movemask_ps(_mm256_cmp_ps(entry, exit, _CMP_LE_OS)) & ((1 << node.count) - 1);
}

// Starts fetching a child that waits on the stack (its four cache lines).
[[gnu::always_inline]] inline void Prefetch(const Bvh8Node* nodes, std::uint32_t child) {
  if ((child & kBvh4Leaf) == 0) {
    const char* line = reinterpret_cast<const char*>(&nodes[child]);
    for (int i = 0; i < 4; ++i) __builtin_prefetch(line + 64 * i);
  }
}

// TraverseClosest4 (bvh.h) for eight children: nearest first, the others on the stack.
template <class Leaf>
void TraverseClosest8(const Bvh8Node* nodes, const TraversalRay8& ray, float t_min, float t_max,
                      Leaf& leaf) {
  struct Entry {
    std::uint32_t child;
    float t;
  };
  // Each level pushes at most 7 entries, and the tree is no deeper than the binary one.
  Entry stack[7 * kMaxDepth + 1];
  int size = 0;
  const __m256 t_min8 = _mm256_set1_ps(t_min);
  std::uint32_t current = 0;
  for (;;) {
    const Bvh8Node& node = nodes[current];
    __m256 entries;
    int hits = ChildEntries8(node, ray, t_min8, _mm256_set1_ps(t_max), &entries);
    if (hits != 0) {
      std::uint32_t next;
      const int first = __builtin_ctz(hits);
      const int others = hits & (hits - 1);
      if (others == 0) {
        next = node.child[first];
      } else {
        alignas(32) float t[8];
        _mm256_store_ps(t, entries);
        if ((others & (others - 1)) == 0) {
          const int second = __builtin_ctz(others);
          const bool swap = t[second] < t[first];
          const int near = swap ? second : first, far = swap ? first : second;
          stack[size++] = {node.child[far], t[far]};
          Prefetch(nodes, node.child[far]);
          next = node.child[near];
        } else {
          Entry sorted[8];
          int n = 0;
          while (hits != 0) {
            const int i = __builtin_ctz(hits);
            hits &= hits - 1;
            const Entry e{node.child[i], t[i]};
            int j = n++;
            while (j > 0 && sorted[j - 1].t > e.t) {
              sorted[j] = sorted[j - 1];
              --j;
            }
            sorted[j] = e;
          }
          for (int j = n - 1; j > 0; --j) {
            stack[size++] = sorted[j];
            Prefetch(nodes, sorted[j].child);
          }
          next = sorted[0].child;
        }
      }
      if ((next & kBvh4Leaf) == 0) {
        current = next;
        continue;
      }
      t_max = leaf(next & ~kBvh4Leaf, t_max);
    }
    for (;;) {
      if (size == 0) return;
      const Entry entry = stack[--size];
      if (!StillOpen(entry.t, t_max)) continue;
      if ((entry.child & kBvh4Leaf) == 0) {
        current = entry.child;
        break;
      }
      t_max = leaf(entry.child & ~kBvh4Leaf, t_max);
    }
  }
}

// TraverseAny4 (bvh.h) for eight children.
template <class Leaf>
bool TraverseAny8(const Bvh8Node* nodes, const TraversalRay8& ray, float t_min, float t_max,
                  const Leaf& leaf) {
  std::uint32_t stack[7 * kMaxDepth + 1];
  int size = 0;
  const __m256 t_min8 = _mm256_set1_ps(t_min), t_max8 = _mm256_set1_ps(t_max);
  std::uint32_t current = 0;
  for (;;) {
    const Bvh8Node& node = nodes[current];
    __m256 unused;
    const int hits = ChildEntries8(node, ray, t_min8, t_max8, &unused);
    if (hits != 0) {
      const int last = 31 - __builtin_clz(hits);
      for (int rest = hits & ~(1 << last); rest != 0; rest &= rest - 1) {
        stack[size++] = node.child[__builtin_ctz(rest)];
        Prefetch(nodes, node.child[__builtin_ctz(rest)]);
      }
      const std::uint32_t next = node.child[last];
      if ((next & kBvh4Leaf) == 0) {
        current = next;
        continue;
      }
      if (leaf(next & ~kBvh4Leaf)) return true;
    }
    for (;;) {
      if (size == 0) return false;
      const std::uint32_t child = stack[--size];
      if ((child & kBvh4Leaf) == 0) {
        current = child;
        break;
      }
      if (leaf(child & ~kBvh4Leaf)) return true;
    }
  }
}

// The leaf test is copied in and out, so that its state lives in registers during the walk.
template <class Leaf>
void ClosestWith(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
                 Leaf& leaf) {
  Leaf local = leaf;
  TraverseClosest8(nodes, TraversalRay8(ray), t_min, t_max, local);
  leaf = local;
}

}  // namespace

void Closest(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
             leaf::SphereClosest& leaf) {
  ClosestWith(nodes, ray, t_min, t_max, leaf);
}

void Closest(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
             leaf::TriangleClosest& leaf) {
  ClosestWith(nodes, ray, t_min, t_max, leaf);
}

bool Any(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
         const leaf::SphereAny& leaf) {
  return TraverseAny8(nodes, TraversalRay8(ray), t_min, t_max, leaf);
}

bool Any(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
         const leaf::TriangleAny& leaf) {
  return TraverseAny8(nodes, TraversalRay8(ray), t_min, t_max, leaf);
}

}  // namespace lancer::accel::avx2

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
