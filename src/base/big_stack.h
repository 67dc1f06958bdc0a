#pragma once

#include <cstddef>
#include <functional>

#include "base/sanitizers.h"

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
inline constexpr std::size_t kStackScale = kAddressSanitizer || kThreadSanitizer ? 8 : 1;

}  // namespace lancer
