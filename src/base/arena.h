#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace lancer {

// A bump allocator for trivially destructible objects. Reset() frees everything at once and
// keeps the first block for reuse; GiveBlocksTo() hands the memory over to another arena.
class Arena {
 public:
  Arena() = default;
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;
  ~Arena() { Reset(/*keep_first=*/false); }

  void* Allocate(std::size_t size, std::size_t align) {
    std::size_t offset = (used_ + align - 1) & ~(align - 1);
    if (blocks_.empty() || offset + size > capacity_) {
      NewBlock(size + align);
      offset = (used_ + align - 1) & ~(align - 1);
    }
    used_ = offset + size;
    return blocks_.back().get() + offset;
  }

  template <typename T, typename... Args>
  T* Make(Args&&... args) {
    static_assert(std::is_trivially_destructible_v<T>, "the arena never runs destructors");
    return new (Allocate(sizeof(T), alignof(T))) T(std::forward<Args>(args)...);
  }

  template <typename T>
  T* MakeArray(std::size_t count) {
    static_assert(std::is_trivially_destructible_v<T>, "the arena never runs destructors");
    T* items = static_cast<T*>(Allocate(sizeof(T) * (count ? count : 1), alignof(T)));
    for (std::size_t i = 0; i < count; ++i) new (items + i) T();
    return items;
  }

  void Reset(bool keep_first = true) {
    retired_.clear();
    if (keep_first && !blocks_.empty()) {
      blocks_.resize(1);
      capacity_ = first_capacity_;
    } else {
      blocks_.clear();
      capacity_ = 0;
    }
    used_ = 0;
  }

  // Moves all blocks into `other`, leaving this arena empty. Objects keep their addresses.
  void GiveBlocksTo(Arena& other) {
    for (auto& block : blocks_) other.retired_.push_back(std::move(block));
    for (auto& block : retired_) other.retired_.push_back(std::move(block));
    blocks_.clear();
    retired_.clear();
    capacity_ = used_ = 0;
  }

 private:
  struct Free {
    void operator()(std::byte* p) const { std::free(p); }
  };
  void NewBlock(std::size_t at_least) {
    const std::size_t size = std::max<std::size_t>(at_least, blocks_.empty() ? 16384 : 65536);
    auto* memory = static_cast<std::byte*>(std::malloc(size));
    if (!memory) throw std::bad_alloc();
    if (blocks_.empty()) first_capacity_ = size;
    blocks_.emplace_back(memory);
    capacity_ = size;
    used_ = 0;
  }

  std::vector<std::unique_ptr<std::byte[], Free>> blocks_;
  std::vector<std::unique_ptr<std::byte[], Free>> retired_;  // blocks given by other arenas
  std::size_t capacity_ = 0;
  std::size_t first_capacity_ = 0;
  std::size_t used_ = 0;
};

}  // namespace lancer
