#pragma once

#include <memory>
#include <type_traits>
#include <utility>

namespace lancer {

// Base (an allocator) whose value-initialisation leaves an element as it is: a vector's
// resize(n) writes nothing, so a buffer sized once for what will be written is not cleared
// first, and its fresh pages are first touched by whoever fills it (clearing them beforehand
// makes the same page faults, on one thread, before the writes).
template <class Base>
struct DefaultInitAllocator : Base {
  template <class U>
  struct rebind {
    using other =
        DefaultInitAllocator<typename std::allocator_traits<Base>::template rebind_alloc<U>>;
  };
  DefaultInitAllocator() = default;
  template <class Other>
  DefaultInitAllocator(const DefaultInitAllocator<Other>&) {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

}  // namespace lancer
