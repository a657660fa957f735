#pragma once
/// A rate group: a Pipeline that runs at a whole multiple of the base period (30 Hz tracking
/// beside 1 kHz control: every 33rd base period). Group k runs in the base periods whose index
/// satisfies index % divisor == phase; the phase spreads several slow groups over different
/// base periods.
///
/// A period that is not a whole multiple of the base period is rounded to the nearest one (at
/// least 1): 30 Hz at 1 kHz gives divisor 33, i.e. 30.30 Hz; at 4 ms, 8 (31.25 Hz). The rounded
/// period is the group's period everywhere (Cycle::period, period()), so nothing computes
/// with the asked-for one; the error is at most half a base period.
///
/// Values cross between groups (and the base loop) only through Latest<T> mailboxes, events
/// through SpscRing<T>: in a group's Cycle, `measurement` and `command` are null (the driver
/// belongs to the base loop), and under RealtimeExecutor each group runs on its own thread.

#include <cstddef>
#include <cstdint>

namespace tandem::runtime {

struct RateGroupParams {
  const char* name = "group";  ///< static string, for messages and reports
  double period = 0.0;         ///< s; rounded to a whole number of base periods
  int divisor = 0;             ///< base periods per run, >= 1; when set, `period` is ignored
  int phase = 0;               ///< base period of the first run, 0..divisor-1
  /// RealtimeExecutor only: SCHED_FIFO priority of the group's thread, below the base loop's;
  /// -1: the base's minus 10 (at least 1) when the base asks for SCHED_FIFO, else none;
  /// 0: do not ask.
  int fifo_priority = -1;
  std::int64_t histogram_bin_ns = 10'000;  ///< RealtimeExecutor: jitter bins (10 µs ...)
  int histogram_bins = 10'000;             ///< ... up to 100 ms, then one overflow bin
  std::size_t event_capacity = 256;        ///< RealtimeExecutor: the group's own EventLog
};

/// When a group runs, on the base loop's period grid.
struct RateSchedule {
  int divisor = 1;
  int phase = 0;
  double period = 0.001;  ///< s, divisor x base period
  bool due(std::int64_t base_index) const noexcept {
    return base_index >= phase && (base_index - phase) % divisor == 0;
  }
};

/// Resolves a group's divisor and phase against the base period (s). Throws ConfigError for a
/// period shorter than the base's (or not finite), a divisor < 1 and a phase outside
/// [0, divisor). Not real-time.
RateSchedule rate_schedule(double base_period, const RateGroupParams& p);

}  // namespace tandem::runtime
