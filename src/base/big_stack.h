#pragma once

#include <cstddef>
#include <functional>

namespace lancer {

// Runs `work` to completion on a thread whose stack has `stack_bytes` (reserved, committed
// only as it is touched), so deep recursion in `work` cannot overflow the main stack.
// Returns false, without running `work`, when such a thread cannot be made.
bool RunWithStack(std::size_t stack_bytes, const std::function<void()>& work);

}  // namespace lancer
