#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace lancer {

// Allocates large blocks (>= 2 MiB) 2 MiB-aligned and asks the kernel for transparent huge
// pages (madvise), which the default "madvise" THP mode otherwise never gives. For arrays of
// millions of elements this cuts page faults (and TLB misses when walking them) ~500-fold.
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

}  // namespace lancer
