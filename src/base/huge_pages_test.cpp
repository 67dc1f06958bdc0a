#include "base/huge_pages.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "base/sanitizers.h"

namespace lancer {
namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;

long MinorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// The kernel's transparent huge page mode: "always", "madvise" or "never" (the bracketed one).
std::string HugePageMode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(in, line);
  const std::size_t open = line.find('['), close = line.find(']');
  if (open == std::string::npos || close == std::string::npos) return "never";
  return line.substr(open + 1, close - open - 1);
}

TEST(HugePages, BlocksFromOneMebibyteAreWholeAlignedHugePages) {
  for (const std::size_t bytes : {kHugePagesFrom, kHugePagesFrom + 1, std::size_t{3} << 20}) {
    void* block = AllocateLarge(bytes);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(block) % kHugePage, 0u) << bytes;
    std::memset(block, 0x5a, bytes);  // all of it is usable
    FreeLarge(block);
  }
}

TEST(HugePages, SmallerBlocksComeFromMallocOnCacheLines) {
  for (const std::size_t bytes : {std::size_t{1}, std::size_t{100}, kHugePagesFrom - 1}) {
    void* block = AllocateLarge(bytes);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(block) % 64, 0u) << bytes;
    std::memset(block, 0x5a, bytes);
    FreeLarge(block);
  }
}

// An 800x600 RGB frame (1.44 MB, under one huge page): first touched in a few page faults,
// where 4 KiB pages take 352. Only where the kernel gives huge pages on request at all.
TEST(HugePages, AFrameIsFirstTouchedInAFewFaults) {
  const std::string mode = HugePageMode();
  LargeVector<std::uint8_t> frame;
  frame.reserve(800 * 600 * 3);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(frame.data()) % kHugePage, 0u);
  if (mode == "never") {
    std::cout << "transparent huge pages are off on this kernel: fault count not checked\n";
    return;
  }
  if (kAddressSanitizer) {
    // AddressSanitizer's allocator places the block, and its shadow (a byte per 8) is touched
    // in 4 KiB pages along with it: the count is the sanitizer's, not the allocator's.
    std::cout << "built with AddressSanitizer: fault count not checked\n";
    return;
  }
  const long before = MinorFaults();
  frame.resize(800 * 600 * 3, 1);
  const long faults = MinorFaults() - before;
  EXPECT_LT(faults, 32) << "transparent huge pages: " << mode;
  EXPECT_EQ(frame[800 * 600 * 3 - 1], 1);
}

// An UninitialisedVector's resize writes nothing: a fresh frame is not touched (no page
// fault) until it is filled, and what a shrink left behind is still there when it grows back.
TEST(HugePages, AnUninitialisedVectorsResizeWritesNothing) {
  UninitialisedVector<std::uint8_t> frame;
  frame.reserve(800 * 600 * 3);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(frame.data()) % kHugePage, 0u);
  if (!kAddressSanitizer) {
    const long before = MinorFaults();
    frame.resize(800 * 600 * 3);
    EXPECT_EQ(MinorFaults() - before, 0);
  }
  UninitialisedVector<std::uint8_t> bytes(4, 9);  // a value given is written
  EXPECT_EQ(bytes, (UninitialisedVector<std::uint8_t>{9, 9, 9, 9}));
  bytes[2] = 7;
  bytes.resize(1);
  bytes.resize(4);
  EXPECT_EQ(bytes[2], 7);
  EXPECT_EQ(bytes.capacity(), 4u);
}

}  // namespace
}  // namespace lancer
