#include "base/huge_pages.h"

#include <sys/mman.h>

#include <cstdlib>

namespace lancer {

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
}  // namespace

void* AllocateLarge(std::size_t bytes) {
  if (bytes < kHugePagesFrom) {
    // Small blocks come from malloc; 64-byte alignment keeps SIMD blocks on cache lines.
    void* p = std::aligned_alloc(64, (bytes + 63) / 64 * 64);
    if (p == nullptr) throw std::bad_alloc();
    return p;
  }
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (p == nullptr) throw std::bad_alloc();
  madvise(p, rounded, MADV_HUGEPAGE);
  return p;
}

void FreeLarge(void* pointer) { std::free(pointer); }

}  // namespace lancer
