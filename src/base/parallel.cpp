#include "base/parallel.h"

#include <thread>
#include <vector>

namespace lancer {

int HardwareThreads() {
  unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

void RunOnThreads(int count, const std::function<void(int worker)>& body) {
  if (count <= 0) count = HardwareThreads();
  std::vector<std::thread> threads;
  threads.reserve(count - 1);
  for (int worker = 1; worker < count; ++worker) threads.emplace_back(body, worker);
  body(0);
  for (std::thread& thread : threads) thread.join();
}

}  // namespace lancer
