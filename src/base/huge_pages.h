#pragma once

#include <cstddef>
#include <new>
#include <type_traits>
#include <vector>

#include "base/uninitialised.h"

namespace lancer {

// Allocates blocks of kHugePagesFrom bytes or more in whole 2 MiB pages, 2 MiB-aligned, and
// asks the kernel for transparent huge pages (madvise), which the default "madvise" THP mode
// otherwise never gives; smaller blocks come from malloc, 64-byte aligned. For arrays of
// millions of elements this cuts page faults (and TLB misses when walking them) ~500-fold.
// A first touch costs the same per page whatever its size: ~9 us for 4 KiB and ~0.15 ms for
// 2 MiB on the 2-core VM of docs/performance.md, so a huge page pays from ~70 KiB on. From
// 1 MiB the rounding at most doubles a block (a 1.4 MB frame: 1 fault instead of 352).
inline constexpr std::size_t kHugePagesFrom = std::size_t{1} << 20;
void* AllocateLarge(std::size_t bytes);
void FreeLarge(void* pointer);

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(AllocateLarge(n * sizeof(T))); }
  void deallocate(T* p, std::size_t) { FreeLarge(p); }
  template <class U>
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator<U>&) {
    return true;
  }
};

// A std::vector for big arrays (BVH nodes, primitive arrays).
template <class T>
using LargeVector = std::vector<T, HugePageAllocator<T>>;

// A LargeVector whose resize leaves the new elements uninitialised (trivial types only;
// base/uninitialised.h): a frame's pixels, each written once by a render thread (clearing the
// frame first, on one thread, cost an 800x600 render ~1 %).
template <class T>
requires std::is_trivially_default_constructible_v<T>
using UninitialisedVector = std::vector<T, DefaultInitAllocator<HugePageAllocator<T>>>;

}  // namespace lancer
