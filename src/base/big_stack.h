#pragma once

#include <cstddef>
#include <functional>

#include "base/sanitizers.h"

namespace lancer {

// Runs `work` to completion on a thread whose stack has `stack_bytes` (reserved, committed
// only as it is touched), so deep recursion in `work` cannot overflow the main stack.
// Returns false, without running `work`, when such a thread cannot be made.
bool RunWithStack(std::size_t stack_bytes, const std::function<void()>& work);

// Runs `beside` on a thread made as RunWithStack makes one while `here` runs on the calling
// thread, and returns when both have (an exception from either is rethrown then, `here`'s
// first). Returns false, without running either, when the thread cannot be made.
bool RunBeside(std::size_t stack_bytes, const std::function<void()>& beside,
               const std::function<void()>& here);

// Bytes of stack left below the caller's frame on a thread started by RunWithStack (a very
// large number on other threads). Deep recursions check it, so that no frame size, however
// a compiler or sanitizer inflates it, can overflow the stack.
std::size_t StackLeft();

// Frames are several times larger under the sanitizers: stack sizes are scaled by this.
inline constexpr std::size_t kStackScale = kAddressSanitizer || kThreadSanitizer ? 8 : 1;

}  // namespace lancer
