#pragma once
/// RateGroupThread: one rate group of a RealtimeExecutor on its own thread, clock-paced with
/// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) to absolute deadlines on the base loop's
/// grid: run j is due at first + (phase + j x divisor) x base period. It has its own jitter
/// histogram (wake-up lateness), overrun count (work that ends after the next deadline: one
/// overrun, then a skip to the first deadline still ahead, each skipped one counted in
/// missed_periods(), as the base loop does) and EventLog (one writer each), and asks for
/// SCHED_FIFO at a priority below the base loop's, so the 1 kHz loop preempts it.
///
/// The loop allocates nothing, throws nothing and takes no lock. stop() returns within one of
/// the group's periods (the thread finishes the sleep it is in). Times: s in results, ns on the
/// clock.

#include <atomic>
#include <cstdint>
#include <thread>

#include "tandem/runtime/event_log.hpp"
#include "tandem/runtime/jitter_histogram.hpp"
#include "tandem/runtime/rate_group.hpp"
#include "tandem/runtime/stage.hpp"

namespace tandem::runtime {

class RateGroupThread {
 public:
  /// The pipeline is not owned and must outlive this. fifo_priority: resolved by the executor
  /// (0: do not ask). Preallocates the histogram and the event log. Not real-time.
  RateGroupThread(Pipeline& pipeline, const RateGroupParams& p, const RateSchedule& schedule,
                  double base_period, int fifo_priority);
  ~RateGroupThread();
  RateGroupThread(const RateGroupThread&) = delete;
  RateGroupThread& operator=(const RateGroupThread&) = delete;

  /// Starts the thread with the base grid's period 0 at `base_first_deadline_ns` (CLOCK_MONOTONIC)
  /// and returns once it has applied its priority. Resets the results. loop_fifo false: the
  /// base loop runs without SCHED_FIFO (refused), so the group does not ask either (it would
  /// preempt the loop). Not real-time.
  void start(std::int64_t base_first_deadline_ns, bool loop_fifo = true);
  /// Asks the loop to end (it does after its current sleep and run).
  void request_stop() noexcept { stop_requested_.store(true, std::memory_order_release); }
  /// request_stop() and join. Idempotent.
  void stop();
  bool running() const noexcept { return thread_.joinable(); }

  /// One run without the sleep (the loop calls it; tests only while the loop is not running).
  void run_one_period() noexcept;

  const char* name() const noexcept { return name_; }
  const RateSchedule& schedule() const noexcept { return schedule_; }
  double period() const noexcept { return schedule_.period; }
  // The counters may be read at any time; the histogram, the events and the grant after stop().
  std::uint64_t periods() const noexcept { return periods_.load(std::memory_order_relaxed); }
  std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  std::uint64_t missed_periods() const noexcept { return missed_.load(std::memory_order_relaxed); }
  const JitterHistogram& jitter() const noexcept { return jitter_; }
  const EventLog& events() const noexcept { return events_; }
  int fifo_priority_asked() const noexcept { return fifo_priority_; }
  bool fifo() const noexcept { return fifo_; }
  /// errno of pthread_setschedparam; 0 if granted or not asked for.
  int fifo_errno() const noexcept { return fifo_errno_; }

 private:
  void loop() noexcept;
  // s: the base loop's time of the period run j is due in (the SimExecutor's convention).
  double time_of(std::int64_t j) const noexcept {
    return static_cast<double>(schedule_.phase + j * schedule_.divisor) * base_period_;
  }

  Pipeline& pipeline_;
  const char* name_;
  RateSchedule schedule_;
  double base_period_;
  std::int64_t period_ns_, base_period_ns_;
  int fifo_priority_;

  JitterHistogram jitter_;
  EventLog events_;
  bool fifo_ = false;
  int fifo_errno_ = 0;

  // Owned by the loop thread while it runs.
  std::int64_t first_deadline_ns_ = 0;
  std::int64_t index_ = 0;  // runs
  std::int64_t slot_ = 0;   // grid slots: runs plus the deadlines skipped after overruns
  bool loop_fifo_ = true;

  std::thread thread_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> ready_{false};
  std::atomic<std::uint64_t> periods_{0}, overruns_{0}, missed_{0};
};

}  // namespace tandem::runtime
