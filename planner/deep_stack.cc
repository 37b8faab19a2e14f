// Copyright 2026 The pomcpe Authors.

#include "planner/deep_stack.h"

#include <pthread.h>

#include <exception>

namespace pomcpe {
namespace {

struct Work {
  absl::FunctionRef<void()> run;
  std::exception_ptr thrown;  // written by the thread, read after the join
};

void* Run(void* arg) {
  Work* work = static_cast<Work*>(arg);
  // An exception leaving a thread's start routine ends the process.
  try {
    work->run();
  } catch (...) {
    work->thrown = std::current_exception();
  }
  return nullptr;
}

}  // namespace

bool RunOnStack(size_t stack_bytes, absl::FunctionRef<void()> work) {
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) != 0) return false;
  pthread_t thread;
  Work job{work, nullptr};
  const bool made = pthread_attr_setstacksize(&attr, stack_bytes) == 0 &&
                    pthread_create(&thread, &attr, &Run, &job) == 0;
  pthread_attr_destroy(&attr);
  if (!made) return false;
  pthread_join(thread, nullptr);
  if (job.thrown != nullptr) std::rethrow_exception(job.thrown);
  return true;
}

}  // namespace pomcpe
