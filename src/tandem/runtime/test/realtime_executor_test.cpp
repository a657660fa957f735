#include "tandem/runtime/realtime_executor.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/runtime/fake_driver.hpp"
#include "tandem/runtime/monotonic_clock.hpp"
#include "tandem/runtime/supervisor.hpp"

namespace tandem::runtime {
namespace realtime_executor_test {

constexpr int kDof = 6;

std::int64_t now_ns() { return monotonic_now_ns(); }

// Busy-waits `busy_ns` in every `every`-th period (index % every == phase), and remembers which.
class SlowStage final : public Stage {
 public:
  SlowStage(int every, int phase, std::int64_t busy_ns, std::int64_t only_at = -1)
      : every_(every), phase_(phase), busy_ns_(busy_ns), only_at_(only_at) {}
  const char* name() const noexcept override { return "slow"; }
  void update(Cycle& c) noexcept override {
    const bool slow = only_at_ >= 0 ? c.index == only_at_ : c.index % every_ == phase_;
    if (!slow) return;
    const std::int64_t until = now_ns() + busy_ns_;
    while (now_ns() < until) {
    }
    slow_periods.fetch_add(1);
  }
  std::atomic<int> slow_periods{0};

 private:
  int every_, phase_;
  std::int64_t busy_ns_, only_at_;
};

// Commands a ramp of 0.1 mrad per period on every joint, so a held command is visible.
class RampStage final : public Stage {
 public:
  const char* name() const noexcept override { return "ramp"; }
  void update(Cycle& c) noexcept override {
    c.command->q_set = JointVec::Constant(kDof, ramp(c.index));
  }
  static double ramp(std::int64_t k) { return 1e-4 * static_cast<double>(k); }
};

FakeDriverParams fake(double period, std::vector<FakeFaultWindow> script = {}) {
  FakeDriverParams p;
  p.dof = kDof;
  p.period = period;
  p.q_start = JointVec::Zero(kDof);
  p.script = std::move(script);
  return p;
}

RealtimeExecutorParams unprivileged(double margin) {
  RealtimeExecutorParams p;
  p.lock_memory = false;  // MCL_FUTURE would cap every later allocation of the test process
  p.fifo_priority = 0;
  p.watchdog_margin = margin;
  return p;
}

std::set<std::int64_t> periods_of(const EventLog& log, const char* kind, double period) {
  std::set<std::int64_t> out;
  for (std::size_t i = 0; i < log.size(); ++i)
    if (std::strcmp(log[i].kind, kind) == 0) out.insert(std::llround(log[i].time / period));
  return out;
}

// Records when each period's stages ended (the last stage of the pipeline), for the model below.
class EndTimes final : public Stage {
 public:
  explicit EndTimes(std::size_t capacity) : end_ns(capacity, 0) {}
  const char* name() const noexcept override { return "end_times"; }
  void update(Cycle& c) noexcept override {
    if (static_cast<std::size_t>(c.index) < end_ns.size())
      end_ns[static_cast<std::size_t>(c.index)] = now_ns();
  }
  std::vector<std::int64_t> end_ns;
};

// What the overrun rule predicts from the stages' end times alone, on the executor's deadline
// grid: a period whose work ended after the next deadline is one overrun, and the schedule then
// jumps to the first deadline still ahead. Returns the periods that overran.
std::set<std::int64_t> predicted_overruns(const std::vector<std::int64_t>& end_ns,
                                          std::int64_t periods, std::int64_t first_deadline,
                                          std::int64_t period_ns) {
  std::set<std::int64_t> out;
  std::int64_t deadline = first_deadline;
  for (std::int64_t k = 0; k < periods; ++k) {
    std::int64_t next = deadline + period_ns;
    if (end_ns[static_cast<std::size_t>(k)] > next) {
      out.insert(k);
      while (next <= end_ns[static_cast<std::size_t>(k)]) next += period_ns;
    }
    deadline = next;
  }
  return out;
}

// A 2 ms stage every 10th period of a 1 ms loop: each slow period is exactly one overrun, in
// that very period, and the deadlines it swallowed count as missed, not as overruns.
// On this shared 2-core machine (no SCHED_FIFO) other processes also delay normal periods past
// their next deadline now and then; those overruns are real and the executor must count them
// too. So the test checks the counter against two truths: every slow period is an overrun
// event of its own index, exactly once; and the overruns are exactly those that the rule
// predicts from the stages' own end times (taken by the last stage, independent of the
// executor's clock reads). A preemption in the few instructions between the last stage and the
// executor's end-of-work clock read could make the two disagree, so one attempt is repeated,
// up to 3. A wrong count (missed periods counted as overruns, an overrun not counted or counted
// in the next period, catching up instead of skipping) fails all of them.
TEST(RealtimeExecutor, CountsEachSlowPeriodAsExactlyOneOverrun) {
  constexpr double kPeriod = 0.001;
  constexpr std::int64_t kPeriodNs = 1'000'000;
  bool agreed = false;
  for (int attempt = 0; attempt < 3 && !agreed; ++attempt) {
    FakeDriver driver(fake(kPeriod));
    SlowStage slow(10, 5, 2'000'000);
    EndTimes ends(4096);
    Pipeline pipeline;
    pipeline.add(slow);
    pipeline.add(ends);
    RealtimeExecutor exec(driver, pipeline, unprivileged(0.05));  // no watchdog stop here
    exec.start(JointVec::Zero(kDof));
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    exec.stop();
    const int n_slow = slow.slow_periods.load();
    const auto periods = static_cast<std::int64_t>(exec.periods());
    ASSERT_GT(n_slow, 10);  // 400 ms: ~30 slow periods
    ASSERT_LT(periods, 4096);
    const std::set<std::int64_t> logged = periods_of(exec.events(), "overrun", kPeriod);
    ASSERT_EQ(exec.events().count("overrun"), exec.overruns());  // one event per overrun
    ASSERT_EQ(logged.size(), exec.overruns());                   // never two in one period
    // Every slow period overran, in its own period.
    for (std::int64_t k = 5; k < periods; k += 10) ASSERT_TRUE(logged.count(k)) << "period " << k;
    EXPECT_GE(exec.missed_periods(), 2u * static_cast<unsigned>(n_slow));
    EXPECT_FALSE(exec.watchdog_tripped());
    const std::set<std::int64_t> predicted =
        predicted_overruns(ends.end_ns, periods, exec.first_deadline_ns(), kPeriodNs);
    agreed = logged == predicted;
    std::printf(
        "attempt %d: %llu overruns, %d slow periods, %zu predicted from the stage times%s\n",
        attempt, static_cast<unsigned long long>(exec.overruns()), n_slow, predicted.size(),
        agreed ? "" : " (disagree: again)");
  }
  EXPECT_TRUE(agreed) << "the overruns never matched the stage times in 3 attempts";
}

TEST(RealtimeExecutor, WatchdogStopsAndHoldsWhenAPeriodIsLateBeyondTheMargin) {
  constexpr double kPeriod = 0.001;
  FakeDriver driver(fake(kPeriod));
  RampStage ramp;
  SlowStage slow(0, 0, 2'000'000, /*only_at=*/100);
  Pipeline pipeline;
  pipeline.add(ramp);
  pipeline.add(slow);
  RealtimeExecutor exec(driver, pipeline, unprivileged(0.0005));
  exec.start(JointVec::Zero(kDof));
  while (exec.periods() < 200) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  exec.stop();
  ASSERT_TRUE(exec.watchdog_tripped());
  const std::set<std::int64_t> trips = periods_of(exec.events(), "watchdog_stop", kPeriod);
  ASSERT_EQ(trips.size(), 1u);  // one event, however long the stop lasts
  const std::int64_t trip = *trips.begin();
  // At the slow period at the latest (a loaded machine may trip earlier), and an overrun's stop
  // names the same period as its "overrun" event.
  EXPECT_LE(trip, 100);
  const std::set<std::int64_t> overruns = periods_of(exec.events(), "overrun", kPeriod);
  if (trip == 100) {
    EXPECT_EQ(overruns.count(100), 1u);
  }
  // The driver got the stop, and the command written last before the trip (in the overrun
  // period itself, or before a period that woke late), not the ramp's newest.
  EXPECT_TRUE(driver.last_command().stop);
  const double held = driver.last_command().q_set[0];
  // (A trip in period 0 leaves the start command: q_expected = 0 = ramp(0).)
  EXPECT_TRUE(held == RampStage::ramp(trip) || held == RampStage::ramp(trip - 1)) << held;
  EXPECT_LT(held, RampStage::ramp(static_cast<std::int64_t>(exec.periods()) - 50));
  // The robot itself stopped where it was (the fake servo holds on the stop output).
  const JointVec q_at_stop = driver.true_q();
  EXPECT_TRUE(q_at_stop.allFinite());
}

TEST(RealtimeExecutor, WatchdogStaysQuietWithinTheMargin) {
  FakeDriver driver(fake(0.001));
  SlowStage slow(0, 0, 300'000, /*only_at=*/50);  // 0.3 ms of a 1 ms period: on time
  Pipeline pipeline;
  pipeline.add(slow);
  RealtimeExecutor exec(driver, pipeline, unprivileged(0.05));
  exec.start(JointVec::Zero(kDof));
  while (exec.periods() < 100) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  exec.stop();
  EXPECT_FALSE(exec.watchdog_tripped());
  EXPECT_FALSE(driver.last_command().stop);
  EXPECT_EQ(exec.jitter().count(), exec.periods());
}

// The cell's loop thread makes no allocation: a stage arms the malloc guard on that thread and
// publishes its count every period, over faults, events, an overrun and a watchdog stop.
TEST(RealtimeExecutor, LoopThreadAllocatesNothing) {
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  class GuardStage final : public Stage {
   public:
    const char* name() const noexcept override { return "malloc_guard"; }
    void update(Cycle&) noexcept override {
      if (!guard_)
        guard_.emplace();
      else
        allocations.store(guard_->count());
      ++periods;
    }
    std::atomic<long> allocations{-1};
    std::atomic<int> periods{0};

   private:
    std::optional<MallocGuard> guard_;
  } guard;
  FakeDriver driver(fake(0.001, {{FakeFault::lost_packet, 20, 30},
                                 {FakeFault::nan_q, 40, 45},
                                 {FakeFault::estop, 50, 60},
                                 {FakeFault::enabling_released, 70, 80}}));
  Supervisor supervisor({JointVec::Constant(kDof, 1.0)});
  RampStage ramp;
  SlowStage slow(0, 0, 2'000'000, /*only_at=*/150);
  Pipeline pipeline;
  pipeline.add(guard);
  pipeline.add(supervisor);
  pipeline.add(ramp);
  pipeline.add(slow);
  pipeline.add(supervisor.output_stage());
  RealtimeExecutor exec(driver, pipeline, unprivileged(0.0005));
  exec.start(JointVec::Zero(kDof));
  while (guard.periods.load() < 250) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  exec.stop();
  EXPECT_EQ(guard.allocations.load(), 0);
  EXPECT_GE(exec.overruns(), 1u);
  EXPECT_TRUE(exec.watchdog_tripped());
  EXPECT_GE(exec.events().count("fault_start"), 4u);
}

TEST(RealtimeExecutor, DriverPacingFollowsTheDriversPeriod) {
  FakeDriverParams dp = fake(0.002);
  dp.pacing = Pacing::driver;
  FakeDriver driver(dp);
  Pipeline pipeline;
  RealtimeExecutor exec(driver, pipeline, unprivileged(0.05));
  EXPECT_DOUBLE_EQ(exec.period(), 0.002);
  const std::int64_t t0 = now_ns();
  exec.start(JointVec::Zero(kDof));
  while (exec.periods() < 50) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  exec.stop();
  const double elapsed = static_cast<double>(now_ns() - t0) * 1e-9;
  // 50 packets 2 ms apart take at least 98 ms: the driver, not a clock of the executor's, paced.
  EXPECT_GE(elapsed, 49 * 0.002);
  EXPECT_EQ(exec.jitter().count() + 1, exec.periods());  // one interval per pair of packets
}

// A driver-paced controller whose stamps come from a script (ms, as RSI's IPOC), read by hand.
class StampDriver final : public RobotDriver {
 public:
  struct Packet {
    std::int64_t stamp_ms;
    Status status;
    DriverFault fault;
  };
  explicit StampDriver(std::vector<Packet> packets) : packets_(std::move(packets)) {}
  DriverInfo info() const override { return {"stamps", kDof, 0.004, Pacing::driver}; }
  void start(const JointVec&) override { k_ = 0; }
  Status read(DriverMeasurement& m) noexcept override {
    const Packet& p = packets_[std::min(k_++, packets_.size() - 1)];
    fault_ = p.fault;
    if (p.status != Status::fault) m.stamp_ns = p.stamp_ms * 1'000'000;  // a fault brings no data
    return p.status;
  }
  Status write(const DriverCommand&) noexcept override { return Status::ok; }
  DriverFault fault() const noexcept override { return fault_; }
  void stop() noexcept override {}

 private:
  std::vector<Packet> packets_;
  std::size_t k_ = 0;
  DriverFault fault_ = DriverFault::none;
};

class TimeStage final : public Stage {
 public:
  const char* name() const noexcept override { return "times"; }
  void update(Cycle& c) noexcept override { times.push_back(c.time); }
  std::vector<double> times;
};

// Driver-paced, the cell's clock is the controller's: a lost packet (IPOC skipped) is 8 ms, not
// 4, and 15 lost ones 64 ms; a repeated stamp, a restart (stamp back) and a jump beyond the
// driver's max_stamp_gap (default 25 periods) go on one period; a read with no data (a timeout,
// a duplicate datagram) leaves the time standing, so the next stamp keeps its own time.
TEST(RealtimeExecutor, DriverPacedTimeFollowsTheControllersStamps) {
  const Status ok = Status::ok, late = Status::invalid_input, fault = Status::fault;
  const DriverFault none = DriverFault::none;
  StampDriver driver({{1000, ok, none},
                      {1004, ok, none},
                      {1012, late, DriverFault::lost_packet},  // one cycle lost
                      {1016, ok, none},
                      {1016, late, DriverFault::stale_stamp},  // repeated
                      {40, late, DriverFault::stale_stamp},    // the controller restarted
                      {44, ok, none},
                      {0, fault, DriverFault::timeout},        // no data
                      {52, ok, none},                          // its own time: 8 ms after 44
                      {900052, ok, none},                      // 15 min ahead: not lost packets
                      {900056, ok, none},
                      {0, fault, DriverFault::protocol_error},  // a duplicate datagram
                      {900060, ok, none},
                      {900124, late, DriverFault::lost_packet}});  // 15 cycles lost
  TimeStage times;
  times.times.reserve(16);
  Pipeline pipeline;
  pipeline.add(times);
  RealtimeExecutor exec(driver, pipeline, unprivileged(0.05));
  exec.reset(JointVec::Zero(kDof));
  const std::vector<double> expected = {0.000, 0.004, 0.012, 0.016, 0.020, 0.024, 0.028,
                                        0.028, 0.036, 0.040, 0.044, 0.044, 0.048, 0.112};
  for (std::size_t k = 0; k < expected.size(); ++k) exec.run_one_period();
  ASSERT_EQ(times.times.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(times.times[k], expected[k], 1e-12) << k;
}

// Clock-paced, the time is index x period exactly (no running sum).
TEST(RealtimeExecutor, ClockPacedTimeIsTheIndexTimesThePeriod) {
  FakeDriver driver(fake(0.001));
  TimeStage times;
  times.times.reserve(10'000);
  Pipeline pipeline;
  pipeline.add(times);
  RealtimeExecutor exec(driver, pipeline, unprivileged(0.05));
  exec.reset(JointVec::Zero(kDof));
  for (int k = 0; k < 10'000; ++k) exec.run_one_period();
  for (int k = 0; k < 10'000; ++k) ASSERT_EQ(times.times[static_cast<std::size_t>(k)], k * 0.001) << k;
}

// A driver-paced read that fails at once (socket gone) must not make the loop spin: the
// executor paces itself at one period per read. Without that: millions of periods in 60 ms.
TEST(RealtimeExecutor, DriverPacedReadsThatFailAtOnceDoNotSpin) {
  constexpr double kPeriod = 0.002;
  FakeDriverParams dp = fake(kPeriod, {{FakeFault::link_down, 0, 1'000'000'000}});
  dp.pacing = Pacing::driver;
  FakeDriver driver(dp);
  Pipeline pipeline;
  RealtimeExecutor exec(driver, pipeline, unprivileged(0.05));
  const std::int64_t t0 = now_ns();
  exec.start(JointVec::Zero(kDof));
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  exec.stop();
  const double elapsed = static_cast<double>(now_ns() - t0) * 1e-9;
  EXPECT_GE(exec.periods(), 2u);
  EXPECT_LE(static_cast<double>(exec.periods()), elapsed / kPeriod + 2.0);
  EXPECT_EQ(driver.reads(), static_cast<std::int64_t>(exec.periods()));
}

TEST(RealtimeExecutor, PrivilegesAreGrantedOrExplained) {
  FakeDriver driver(fake(0.001));
  Pipeline pipeline;
  RealtimeExecutorParams p;
  p.fifo_priority = 10;
  p.lock_memory = false;
  RealtimeExecutor exec(driver, pipeline, p);
  exec.start(JointVec::Zero(kDof));
  while (exec.periods() < 5) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  exec.stop();
  const std::string msg = exec.setup_message();
  if (exec.setup().fifo) {
    EXPECT_NE(msg.find("SCHED_FIFO priority 10."), std::string::npos) << msg;
  } else {
    EXPECT_NE(exec.setup().fifo_errno, 0);
    EXPECT_NE(msg.find(std::strerror(exec.setup().fifo_errno)), std::string::npos) << msg;
    EXPECT_NE(msg.find("ulimit -r"), std::string::npos) << msg;
    EXPECT_NE(msg.find("rtprio"), std::string::npos) << msg;
    EXPECT_NE(msg.find("CAP_SYS_NICE"), std::string::npos) << msg;
  }
  EXPECT_GT(exec.periods(), 0u);  // it ran regardless
}

TEST(RealtimeExecutor, BadParametersAreConfigErrors) {
  FakeDriver driver(fake(0.001));
  Pipeline pipeline;
  RealtimeExecutorParams p;
  p.fifo_priority = 100;
  EXPECT_THROW(RealtimeExecutor(driver, pipeline, p), ConfigError);
  p = {};
  p.period = -1.0;
  EXPECT_THROW(RealtimeExecutor(driver, pipeline, p), ConfigError);
}

}  // namespace realtime_executor_test
}  // namespace tandem::runtime
