// Copyright 2026 The pomcpe Authors.

#include "planner/deep_stack.h"

#include <pthread.h>

namespace pomcpe {
namespace {

void* Run(void* work) {
  (*static_cast<absl::FunctionRef<void()>*>(work))();
  return nullptr;
}

}  // namespace

bool RunOnStack(size_t stack_bytes, absl::FunctionRef<void()> work) {
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) != 0) return false;
  pthread_t thread;
  const bool made = pthread_attr_setstacksize(&attr, stack_bytes) == 0 &&
                    pthread_create(&thread, &attr, &Run, &work) == 0;
  pthread_attr_destroy(&attr);
  if (made) pthread_join(thread, nullptr);
  return made;
}

}  // namespace pomcpe
