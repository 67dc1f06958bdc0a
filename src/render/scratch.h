#pragma once

#include <new>
#include <type_traits>

namespace lancer::render {

// Room for N values of T, not initialized: a packet's arrays are written only where they are
// used (constructing all of them at each call, as `T name[N]` does, was a tenth of Annex A's
// frame once the mirror rays of a packet were traced together, in calls of a few rays).
template <class T, int N>
class Scratch {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  T* data() { return std::launder(reinterpret_cast<T*>(bytes_)); }
  T& operator[](int i) { return data()[i]; }

 private:
  alignas(T) unsigned char bytes_[N * sizeof(T)];
};

}  // namespace lancer::render
