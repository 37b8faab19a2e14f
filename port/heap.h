// Copyright 2026 The pomcpe Authors.
//
// Giving freed heap memory back to the system. glibc keeps what a program
// frees for reuse, so after a big tree or a big model file is freed the
// server's RSS, which is what operators watch, would stay where it peaked.
//
// Under AddressSanitizer or ThreadSanitizer the sanitizer's allocator serves
// every malloc and glibc's heap is never set up: malloc_trim then walks
// arenas that do not exist and crashes when called from a thread other than
// the main one (google/sanitizers issue 1721; seen here as a SEGV in mtrim
// with four threads loading models at once). There is nothing of glibc's to
// give back in those builds, so nothing is done.

#ifndef POMCPE_PORT_HEAP_H_
#define POMCPE_PORT_HEAP_H_

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define POMCPE_SANITIZED_HEAP 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define POMCPE_SANITIZED_HEAP 1
#endif
#endif

namespace pomcpe {

// Returns glibc's free heap memory to the system. It can take milliseconds
// and stalls other threads that allocate meanwhile: keep it off hot paths.
inline void ReleaseFreeHeapMemory() {
#if defined(__GLIBC__) && !defined(POMCPE_SANITIZED_HEAP)
  malloc_trim(0);
#endif
}

}  // namespace pomcpe

#endif  // POMCPE_PORT_HEAP_H_
