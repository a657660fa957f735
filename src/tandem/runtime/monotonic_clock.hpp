#pragma once
/// The clock of the real-time loops: CLOCK_MONOTONIC in ns (never steps with NTP or the date),
/// and a sleep to an absolute time on it (no drift: each deadline is t0 + k x period, not "a
/// period after whenever the last one woke"). Both are real-time safe.

#include <cerrno>
#include <cstdint>
#include <ctime>

namespace tandem::runtime {

inline std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

/// Sleeps until CLOCK_MONOTONIC reaches t_ns (returns at once if it has), resuming after signals.
inline void sleep_until_ns(std::int64_t t_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

/// Work that ended at end_ns, after its next deadline next_ns on a grid of period_ns: how many
/// deadlines of the grid it passed (next_ns included). A loop that skips them goes on at
/// next_ns + passed x period_ns, the first deadline still ahead.
inline std::int64_t deadlines_passed(std::int64_t next_ns, std::int64_t end_ns,
                                     std::int64_t period_ns) noexcept {
  return (end_ns - next_ns) / period_ns + 1;
}

}  // namespace tandem::runtime
