#pragma once
/// The deterministic executor: lock-step with the MuJoCo cell. Each control period (the
/// SimDriver's tick, before the physics step of that time): worker lane publishes what is due →
/// driver.read → pipeline → driver.write → the lane runs the jobs posted in the period; then
/// the cell steps its physics until the next period. Same seed, same run, bit for bit.
///
/// Cycle::time is the cell's clock (MuJoCo's accumulated time, what the runners always used),
/// not index x period, so that ported runners stay bit-identical.
///
/// Rate groups (add_rate_group) run in lock-step too: group k runs in the base periods where
/// index % divisor == phase, after driver.write and before the lane's jobs (so a job a group
/// posts runs in that period). After the base pipeline, because under RealtimeExecutor a
/// group runs on its own thread while the base loop goes on: what a group publishes in
/// period i is read by the base in period i + 1 at the earliest, in both executors, and the
/// group reads what the base published in period i. Without groups a period is unchanged.

#include <cstdint>
#include <functional>
#include <vector>

#include "tandem/runtime/event_log.hpp"
#include "tandem/runtime/jitter_histogram.hpp"
#include "tandem/runtime/rate_group.hpp"
#include "tandem/runtime/sim_driver.hpp"
#include "tandem/runtime/stage.hpp"
#include "tandem/runtime/worker_lane.hpp"

namespace tandem::runtime {

struct SimRunStats {
  double sim_time = 0.0;   ///< s, cell time at the end
  double wall_time = 0.0;  ///< s, of the stepping loop
  long steps = 0;          ///< physics steps taken
  long overruns = 0;       ///< paced runs: steps whose work ended past their deadline
  double real_time_factor() const noexcept { return sim_time / (wall_time > 1e-9 ? wall_time : 1e-9); }
};

/// How far to run and how to report progress (the app's progress bar, through a callback, so
/// runtime does not depend on app).
struct SimRunLimits {
  long max_steps = 0;                  ///< physics steps at most
  std::function<bool()> done;          ///< checked after every physics step; empty: never
  double expected_time = 0.0;          ///< s, for the progress fraction (0: max_steps)
  long progress_every = 200;           ///< physics steps between progress calls
  std::function<void(double)> progress;  ///< fraction in [0, 1]
  /// > 0: paced to the wall clock at this multiple of real time (`tandem run --live`): the step
  /// that reaches cell time t is due at start + t / pace (monotonic clock, absolute sleeps); a
  /// step whose work ends past its deadline is an overrun (no sleep, no catch-up skipped).
  /// 0: as fast as it goes (every other run; deterministic either way: pacing only sleeps).
  double pace = 0.0;
  /// Paced runs: how late each wake-up was against its deadline (not owned; may be null).
  JitterHistogram* lateness = nullptr;
};

class SimExecutor final : public SimDriver::PeriodHook {
 public:
  /// None owned; all must outlive the executor. `lane` may be null (no worker jobs).
  SimExecutor(sim::Cell& cell, SimDriver& driver, Pipeline& pipeline, EventLog& events,
              WorkerLane* lane = nullptr);
  ~SimExecutor() override;
  /// Adds a rate group (not owned; must outlive the executor), resolved against the driver's
  /// period (ConfigError for a bad one); groups run in the order added. Call before run();
  /// the RealtimeExecutor-only fields of `p` are ignored. Returns the group's index.
  std::size_t add_rate_group(Pipeline& pipeline, const RateGroupParams& p);
  /// Starts the driver (joint count checked) with q0 as the held command. Not real-time.
  void start(const JointVec& q0);
  /// Steps the cell; exceptions from MuJoCo setup propagate, the periods themselves throw nothing.
  SimRunStats run(const SimRunLimits& limits);

  void on_period() noexcept override;

  std::int64_t periods() const noexcept { return index_; }
  const DriverMeasurement& measurement() const noexcept { return measurement_; }
  const DriverCommand& command() const noexcept { return command_; }
  std::uint64_t read_faults() const noexcept { return read_faults_; }
  std::uint64_t write_faults() const noexcept { return write_faults_; }
  std::size_t rate_groups() const noexcept { return groups_.size(); }
  const RateSchedule& rate_schedule_of(std::size_t k) const noexcept { return groups_[k].schedule; }
  /// Times group k has run.
  std::int64_t rate_group_runs(std::size_t k) const noexcept { return groups_[k].runs; }

 private:
  struct Group {
    Pipeline* pipeline;
    RateSchedule schedule;
    std::int64_t runs = 0;
  };
  void run_rate_groups(double time) noexcept;

  sim::Cell& cell_;
  SimDriver& driver_;
  Pipeline& pipeline_;
  EventLog& events_;
  WorkerLane* lane_;
  std::int64_t index_ = 0;
  double period_;
  DriverMeasurement measurement_;
  DriverCommand command_;
  DriverFault last_fault_ = DriverFault::none, last_write_fault_ = DriverFault::none;
  std::uint64_t read_faults_ = 0, write_faults_ = 0;
  std::vector<Group> groups_;
};

}  // namespace tandem::runtime
