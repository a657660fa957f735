#pragma once
/// What every real-time thread of the executor does once before its loop: touch its stack's
/// pages (so the loop takes no page fault growing it) and ask for SCHED_FIFO. Both are
/// real-time safe.

#include <pthread.h>
#include <sched.h>

#include <cstddef>

namespace tandem::runtime {

inline void prefault_stack() noexcept {
  constexpr std::size_t kBytes = 64 * 1024;
  unsigned char buf[kBytes];
  for (std::size_t i = 0; i < kBytes; i += 4096) buf[i] = 0;
  __asm__ __volatile__("" : : "r"(buf) : "memory");  // the writes must happen
}

/// SCHED_FIFO at `priority` (1..99) for the calling thread: 0, or the error number.
inline int request_fifo(int priority) noexcept {
  sched_param sp{};
  sp.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
}

}  // namespace tandem::runtime
