#pragma once

#include <functional>

namespace lancer {

// The number of hardware threads, at least 1.
int HardwareThreads();

// Runs body(worker) for worker = 0 .. count-1, each on its own thread (worker 0 on the calling
// thread), and returns when all have finished. count <= 0 means HardwareThreads().
void RunOnThreads(int count, const std::function<void(int worker)>& body);

}  // namespace lancer
