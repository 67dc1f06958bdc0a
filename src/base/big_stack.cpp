#include "base/big_stack.h"

#include <pthread.h>

#include <exception>

namespace lancer {
namespace {

struct Job {
  const std::function<void()>* work;
  std::exception_ptr error;
};

// The lowest address of the current thread's stack, when RunWithStack made the thread.
thread_local const char* t_stack_low = nullptr;

void* RunJob(void* argument) {
  auto* job = static_cast<Job*>(argument);
  pthread_attr_t attributes;
  if (pthread_getattr_np(pthread_self(), &attributes) == 0) {
    void* low = nullptr;
    std::size_t size = 0;
    if (pthread_attr_getstack(&attributes, &low, &size) == 0)
      t_stack_low = static_cast<const char*>(low);
    pthread_attr_destroy(&attributes);
  }
  try {
    (*job->work)();
  } catch (...) {
    job->error = std::current_exception();
  }
  return nullptr;
}

// Starts `job` on a new thread with a stack of `stack_bytes`: false when it cannot be made.
bool Start(std::size_t stack_bytes, Job* job, pthread_t* thread) {
  pthread_attr_t attributes;
  if (pthread_attr_init(&attributes) != 0) return false;
  const bool made = pthread_attr_setstacksize(&attributes, stack_bytes) == 0 &&
                    pthread_create(thread, &attributes, RunJob, job) == 0;
  pthread_attr_destroy(&attributes);
  return made;
}

}  // namespace

std::size_t StackLeft() {
  if (t_stack_low == nullptr) return static_cast<std::size_t>(-1);
  const char* here = static_cast<const char*>(__builtin_frame_address(0));
  return here > t_stack_low ? static_cast<std::size_t>(here - t_stack_low) : 0;
}

bool RunWithStack(std::size_t stack_bytes, const std::function<void()>& work) {
  return RunBeside(stack_bytes, work, [] {});
}

bool RunBeside(std::size_t stack_bytes, const std::function<void()>& beside,
               const std::function<void()>& here) {
  Job job{&beside, nullptr};
  pthread_t thread;
  if (!Start(stack_bytes, &job, &thread)) return false;
  std::exception_ptr error;
  try {
    here();
  } catch (...) {
    error = std::current_exception();
  }
  pthread_join(thread, nullptr);
  if (error) std::rethrow_exception(error);
  if (job.error) std::rethrow_exception(job.error);
  return true;
}

}  // namespace lancer
