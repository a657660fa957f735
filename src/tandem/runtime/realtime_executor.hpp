#pragma once
/// RealtimeExecutor: runs one rate group on a real clock, on its own thread, every period:
/// driver.read -> pipeline -> driver.write.
///   - Pacing: Pacing::clock sleeps with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) to
///     absolute deadlines t0 + k x period (no drift); Pacing::driver lets read() block until the
///     controller's packet arrives (RSI, EGM, FRI), and the packet sets the period.
///   - Privileges: mlockall(MCL_CURRENT | MCL_FUTURE) and SCHED_FIFO at a set priority, each when
///     the process may; otherwise one clear message (setup_message()) and it runs unprivileged.
///   - Jitter: the wake-up lateness of every period against its deadline (under driver pacing:
///     how much longer than one period the packet took) in a preallocated JitterHistogram.
///   - Overruns: a period whose work ends after the next deadline counts one overrun; the
///     schedule then skips to the next deadline still in the future, and every deadline skipped
///     counts once in missed_periods().
///   - Watchdog: when a period is late by more than `watchdog_margin` (its wake-up, or its work's
///     end past the next deadline), the executor latches a stop: from then on every command it
///     writes has stop = true and q_set held at the last one written before the trip (under
///     clock pacing it writes that at once), and it logs one "watchdog_stop" event, at the time
///     of the period that was late (the same period an "overrun" event names).
///   - A driver-paced read() that fails in under half a period (no socket, a socket error, a
///     flood of foreign datagrams) does not pace the loop: the executor then sleeps until the
///     previous read's return + one period, so it never spins at SCHED_FIFO.
/// The loop allocates nothing, throws nothing and takes no lock; run_one_period() is the work of
/// one period without the sleep, for benchmarks and single-threaded tests. Times: s in the
/// parameters and results, ns on the clock.
///
/// Rate groups (add_rate_group): each slower Pipeline runs on a RateGroupThread of its own,
/// started after the loop thread and stopped with it, clock-paced on the loop's deadline grid
/// (run j due in base period phase + j x divisor; under driver pacing the grid starts at
/// start()), at a SCHED_FIFO priority below the loop's. Values cross between the threads only
/// through Latest<T>, events through SpscRing<T>; the loop never waits for a group.
///
/// Recording (add_recorder): a RecorderWriter thread (normal priority) drains the Recorder into
/// the run's CSV while the loop runs; a full ring drops rows, counted, and the first drop of a
/// run logs one "recorder_drop" event (value: rows dropped so far).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/runtime/event_log.hpp"
#include "tandem/runtime/jitter_histogram.hpp"
#include "tandem/runtime/rate_group_thread.hpp"
#include "tandem/runtime/recorder_writer.hpp"
#include "tandem/runtime/robot_driver.hpp"
#include "tandem/runtime/stage.hpp"

namespace tandem::runtime {

struct RealtimeExecutorParams {
  double period = 0.0;                    ///< s; 0: the driver's period
  double watchdog_margin = 0.0;           ///< s a period may be late before the stop; 0: one period
  bool lock_memory = true;                ///< try mlockall(MCL_CURRENT | MCL_FUTURE)
  int fifo_priority = 80;                 ///< SCHED_FIFO priority 1..99 to ask for; 0: do not ask
  std::int64_t histogram_bin_ns = 1'000;  ///< ns, jitter histogram resolution
  int histogram_bins = 10'000;            ///< bins (beyond them: one overflow bin)
  std::size_t event_capacity = 1024;      ///< events kept (EventLog)

  /// The keys a scenario sets in `cell.runtime.executor` (the period is the driver's).
  template <class V>
  void visit(V& v) {
    v("watchdog_margin", watchdog_margin, Range::closed(0.0, 10.0), "s");
    v("lock_memory", lock_memory);
    v("fifo_priority", fifo_priority, Range::closed(0, 99));
  }
};

/// What the operating system granted when the loop thread started.
struct RealtimeSetup {
  bool memory_locked = false;
  int mlock_errno = 0;  ///< errno of mlockall, 0 if it succeeded or was not asked for
  bool fifo = false;
  int fifo_priority = 0;
  int fifo_errno = 0;  ///< errno of pthread_setschedparam, 0 if it succeeded or was not asked for
};

class RealtimeExecutor {
 public:
  /// Neither is owned; both must outlive the executor. Validates the parameters (ConfigError)
  /// and preallocates the histogram and the event log. Not real-time.
  RealtimeExecutor(RobotDriver& driver, Pipeline& pipeline, const RealtimeExecutorParams& p = {});
  ~RealtimeExecutor();
  RealtimeExecutor(const RealtimeExecutor&) = delete;
  RealtimeExecutor& operator=(const RealtimeExecutor&) = delete;

  /// Adds a rate group on a thread of its own (the pipeline is not owned and must outlive the
  /// executor). Its divisor and phase are resolved against period() (rate_group.hpp);
  /// p.fifo_priority must be below the loop's (ConfigError otherwise, or for a bad schedule).
  /// Not while running (std::logic_error). Returns the group's index.
  std::size_t add_rate_group(Pipeline& pipeline, const RateGroupParams& p);
  std::size_t rate_groups() const noexcept { return groups_.size(); }
  const RateGroupThread& rate_group(std::size_t k) const noexcept { return *groups_[k]; }

  /// Drains `recorder` (written by stages of this executor; not owned) into `csv` every
  /// `interval` s while running: start() creates the file (std::runtime_error if it cannot),
  /// stop() writes the rows left after the loops have ended. Not while running
  /// (std::logic_error). Returns the writer's index.
  std::size_t add_recorder(Recorder& recorder, const std::filesystem::path& csv,
                           double interval = 0.05);
  const RecorderWriter& recorder_writer(std::size_t k) const noexcept {
    return *recorders_[k].writer;
  }

  /// Starts the recorder writers, the driver (driver.start(q_expected); may throw), the loop
  /// thread and the rate groups' threads, and returns once each thread has applied its
  /// privileges. Not real-time.
  void start(const JointVec& q_expected);
  /// Starts the driver and resets the state and results without starting the thread: then
  /// run_one_period() steps the cell by hand (tests, benchmarks). start() calls it. Not RT.
  void reset(const JointVec& q_expected);
  /// Asks the loop and the groups to end after their current period, joins them, stops the
  /// driver, then the recorder writers (each drains what is left). Idempotent.
  void stop();
  bool running() const noexcept { return running_.load(std::memory_order_acquire); }

  /// One period without the sleep: read, pipeline, watchdog override, write. Real-time safe.
  /// The loop calls it; call it directly only while the loop is not running.
  void run_one_period() noexcept;

  // Results. The counters may be read at any time; the histogram, the events, the setup and
  // last_command() only after stop() (or before start()): the loop thread writes them without
  // a lock, so reading them while it runs is a data race.
  std::uint64_t periods() const noexcept { return periods_.load(std::memory_order_relaxed); }
  std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  std::uint64_t missed_periods() const noexcept { return missed_.load(std::memory_order_relaxed); }
  bool watchdog_tripped() const noexcept { return tripped_.load(std::memory_order_acquire); }
  const JitterHistogram& jitter() const noexcept { return jitter_; }
  const EventLog& events() const noexcept { return events_; }
  EventLog& events() noexcept { return events_; }
  const RealtimeSetup& setup() const noexcept { return setup_; }
  /// One paragraph on what was granted, what failed (errno text) and how to allow it.
  std::string setup_message() const;
  double period() const noexcept { return period_s_; }
  /// Pacing::clock: CLOCK_MONOTONIC deadline of period 0, ns; period k's deadline is on the grid
  /// first + j x period (j >= k once periods were skipped). 0 before the loop has started.
  std::int64_t first_deadline_ns() const noexcept {
    return first_deadline_ns_.load(std::memory_order_acquire);
  }
  const DriverCommand& last_command() const noexcept { return command_; }

 private:
  void loop() noexcept;
  void apply_privileges() noexcept;
  void trip(double late_s, double time) noexcept;  // time: s, Cycle::time of the period  // logged at that period

  RobotDriver& driver_;
  Pipeline& pipeline_;
  RealtimeExecutorParams p_;
  Pacing pacing_ = Pacing::clock;
  double period_s_ = 0.001;
  std::int64_t period_ns_ = 1'000'000;
  std::int64_t margin_ns_ = 1'000'000;

  JitterHistogram jitter_;
  EventLog events_;
  RealtimeSetup setup_;

  // Owned by the loop thread while it runs.
  DriverMeasurement measurement_;
  DriverCommand command_;
  JointVec held_q_;
  std::int64_t index_ = 0;
  // Cycle::time: under driver pacing the controller's stamps (a lost packet is a period the
  // robot lived through), offset to start on the period grid; else index x period.
  double cell_time(Status read_status) noexcept;
  double last_time_ = 0.0;  // s, Cycle::time of the last period run (also for our own events)
  bool have_time_ = false, have_stamp_ = false;
  std::int64_t stamp0_ns_ = 0, last_stamp_ns_ = 0;
  std::int64_t max_stamp_gap_ns_ = 0;  // a larger forward jump is a restart (DriverInfo)
  std::int64_t read_done_ns_ = 0;  // Pacing::driver: when read() returned
  bool read_returned_early_ = false;  // Pacing::driver: it failed in under half a period

  std::thread thread_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> running_{false};
  std::atomic<bool> ready_{false};
  std::atomic<bool> tripped_{false};
  std::atomic<std::uint64_t> periods_{0}, overruns_{0}, missed_{0};
  std::atomic<std::int64_t> first_deadline_ns_{0};

  std::vector<std::unique_ptr<RateGroupThread>> groups_;
  struct RecorderTap {
    std::unique_ptr<RecorderWriter> writer;
    std::uint64_t dropped_at_start = 0;  // the recorder's count when the run started
    bool drop_logged = false;            // owned by the loop thread
  };
  std::vector<RecorderTap> recorders_;
};

}  // namespace tandem::runtime
