#pragma once
// DDS tests: a participant on the shipped loopback configuration and a domain of the test's
// own (each TEST is its own ctest process and ctest -j runs them side by side: a shared domain
// would let one test see another's samples), and a bounded wait.
#include <chrono>
#include <functional>
#include <thread>

#include "tandem/runtime/dds_participant.hpp"

namespace tandem::runtime::dds_test {

/// Domain ids of the runtime's DDS tests (each used by one TEST only): 120..139.
inline DdsParams loopback(int domain) {
  DdsParams p;
  p.domain_id = domain;
  p.config = loopback_config();
  return p;
}

/// Calls step() every 10 ms until done() or `seconds` passed; returns done().
inline bool wait_until(const std::function<bool()>& done, double seconds,
                       const std::function<void()>& step = {}) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    if (step) step();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace tandem::runtime::dds_test
