#pragma once

#include <cstddef>
#include <functional>

namespace lancer {

// Runs `work` to completion on a thread whose stack has `stack_bytes` (reserved, committed
// only as it is touched), so deep recursion in `work` cannot overflow the main stack.
// Returns false, without running `work`, when such a thread cannot be made.
bool RunWithStack(std::size_t stack_bytes, const std::function<void()>& work);

// Bytes of stack left below the caller's frame on a thread started by RunWithStack (a very
// large number on other threads). Deep recursions check it, so that no frame size, however
// a compiler or sanitizer inflates it, can overflow the stack.
std::size_t StackLeft();

// Frames are several times larger under the sanitizers: stack sizes are scaled by this.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr std::size_t kStackScale = 8;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr std::size_t kStackScale = 8;
#else
inline constexpr std::size_t kStackScale = 1;
#endif
#else
inline constexpr std::size_t kStackScale = 1;
#endif

}  // namespace lancer
