#include "tandem/runtime/realtime_executor.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include <fmt/format.h>

#include "tandem/core/config.hpp"
#include "tandem/runtime/monotonic_clock.hpp"
#include "tandem/runtime/rt_thread.hpp"

namespace tandem::runtime {

RealtimeExecutor::RealtimeExecutor(RobotDriver& driver, Pipeline& pipeline,
                                   const RealtimeExecutorParams& p)
    : driver_(driver),
      pipeline_(pipeline),
      p_(p),
      jitter_(p.histogram_bin_ns, p.histogram_bins),
      events_(p.event_capacity) {
  const std::string file = "RealtimeExecutorParams";
  const DriverInfo info = driver_.info();
  pacing_ = info.pacing;
  period_s_ = p_.period > 0.0 ? p_.period : info.period;
  if (!(p_.period >= 0.0) || !(period_s_ > 0.0 && period_s_ <= 1.0))
    throw ConfigError(file, "period", std::to_string(period_s_), "(0, 1] s, or 0 for the driver's");
  if (!(p_.watchdog_margin >= 0.0) || !std::isfinite(p_.watchdog_margin))
    throw ConfigError(file, "watchdog_margin", std::to_string(p_.watchdog_margin),
                      ">= 0 s (0: one period)");
  if (p_.fifo_priority < 0 || p_.fifo_priority > 99)
    throw ConfigError(file, "fifo_priority", std::to_string(p_.fifo_priority),
                      "0 (do not ask) or 1..99");
  period_ns_ = std::llround(period_s_ * 1e9);
  margin_ns_ = p_.watchdog_margin > 0.0 ? std::llround(p_.watchdog_margin * 1e9) : period_ns_;
  max_stamp_gap_ns_ =
      std::llround((info.max_stamp_gap > 0.0 ? info.max_stamp_gap : 25.0 * period_s_) * 1e9);
}

RealtimeExecutor::~RealtimeExecutor() { stop(); }

std::size_t RealtimeExecutor::add_rate_group(Pipeline& pipeline, const RateGroupParams& p) {
  if (running()) throw std::logic_error("RealtimeExecutor::add_rate_group while running");
  const RateSchedule schedule = rate_schedule(period_s_, p);
  const std::string file = std::string("RateGroupParams (") + p.name + ")";
  // Below the loop's priority, so the 1 kHz loop always preempts a group.
  int priority = p.fifo_priority;
  if (priority < -1)
    throw ConfigError(file, "fifo_priority", std::to_string(priority), "-1 (default), 0 or 1..98");
  if (priority == -1) priority = p_.fifo_priority > 1 ? std::max(1, p_.fifo_priority - 10) : 0;
  if (priority > 0 && priority >= p_.fifo_priority)
    throw ConfigError(file, "fifo_priority", std::to_string(priority),
                      p_.fifo_priority > 0
                          ? "0 (do not ask) or 1.." + std::to_string(p_.fifo_priority - 1) +
                                " (below the loop's " + std::to_string(p_.fifo_priority) + ")"
                          : "0: the loop does not ask for SCHED_FIFO, and a SCHED_FIFO group "
                            "would preempt it");
  groups_.push_back(std::make_unique<RateGroupThread>(pipeline, p, schedule, period_s_, priority));
  return groups_.size() - 1;
}

std::size_t RealtimeExecutor::add_recorder(Recorder& recorder, const std::filesystem::path& csv,
                                           double interval) {
  if (running()) throw std::logic_error("RealtimeExecutor::add_recorder while running");
  recorders_.push_back(RecorderTap{std::make_unique<RecorderWriter>(recorder, csv, interval)});
  return recorders_.size() - 1;
}

void RealtimeExecutor::start(const JointVec& q_expected) {
  if (running()) return;
  try {
    for (RecorderTap& r : recorders_) {  // the files first: a path that cannot be written throws
      r.writer->start();
      r.dropped_at_start = r.writer->recorder().dropped();
      r.drop_logged = false;
    }
    reset(q_expected);
  } catch (...) {
    for (RecorderTap& r : recorders_) r.writer->stop();
    throw;
  }
  stop_requested_ = false;
  ready_ = false;
  running_ = true;
  thread_ = std::thread([this] { loop(); });
  while (!ready_.load(std::memory_order_acquire)) std::this_thread::yield();
  // The groups' deadlines on the loop's grid (driver pacing has none: one from now).
  const std::int64_t grid =
      pacing_ == Pacing::clock ? first_deadline_ns() : monotonic_now_ns() + period_ns_;
  // setup_ is the loop thread's, published by ready_: a loop refused SCHED_FIFO must not be
  // preempted by a group that was granted it.
  for (auto& g : groups_) g->start(grid, setup_.fifo);
}

void RealtimeExecutor::reset(const JointVec& q_expected) {
  driver_.start(q_expected);
  measurement_ = DriverMeasurement{};
  measurement_.q = q_expected;
  measurement_.qd = JointVec::Zero(q_expected.size());
  command_ = DriverCommand{q_expected, false};
  held_q_ = q_expected;
  index_ = 0;
  last_time_ = 0.0, have_time_ = have_stamp_ = false, stamp0_ns_ = last_stamp_ns_ = 0;
  jitter_.clear();
  events_.clear();
  setup_ = RealtimeSetup{};
  periods_ = overruns_ = missed_ = 0;
  first_deadline_ns_ = 0;
  tripped_ = false;
}

void RealtimeExecutor::stop() {
  if (!thread_.joinable()) return;
  stop_requested_.store(true, std::memory_order_release);
  for (auto& g : groups_) g->request_stop();
  thread_.join();
  driver_.stop();  // at once: under driver pacing nobody answers the controller from here on
  for (auto& g : groups_) g->stop();  // each within one of its periods
  if (setup_.memory_locked) munlockall();
  running_.store(false, std::memory_order_release);
  for (RecorderTap& r : recorders_) r.writer->stop();  // the loops have ended: the rest
}

void RealtimeExecutor::apply_privileges() noexcept {
  if (p_.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
      setup_.memory_locked = true;
    else
      setup_.mlock_errno = errno;
  }
  if (p_.fifo_priority > 0) {
    const int rc = request_fifo(p_.fifo_priority);
    if (rc == 0) {
      setup_.fifo = true;
      setup_.fifo_priority = p_.fifo_priority;
    } else {
      setup_.fifo_errno = rc;
    }
  }
}

std::string RealtimeExecutor::setup_message() const {
  std::string m;
  if (!p_.lock_memory)
    m += "memory: not locked (not asked for).\n";
  else if (setup_.memory_locked)
    m += "memory: locked (mlockall MCL_CURRENT|MCL_FUTURE).\n";
  else
    m += fmt::format(
        "memory: mlockall(MCL_CURRENT|MCL_FUTURE) failed: {}; running with pageable memory (a page "
        "fault can add latency). To allow it: raise the locked-memory limit (`ulimit -l "
        "unlimited`, "
        "or '<user> - memlock unlimited' in /etc/security/limits.conf) or give the binary "
        "CAP_IPC_LOCK.\n",
        std::strerror(setup_.mlock_errno));
  if (p_.fifo_priority == 0)
    m += "scheduling: normal (SCHED_FIFO not asked for).\n";
  else if (setup_.fifo)
    m += fmt::format("scheduling: SCHED_FIFO priority {}.\n", setup_.fifo_priority);
  else
    m += fmt::format(
        "scheduling: SCHED_FIFO priority {} refused: {}; running at normal priority (other "
        "processes can delay the loop). To allow it: `ulimit -r {}` (or '<user> - rtprio 99' in "
        "/etc/security/limits.conf, then log in again) or give the binary CAP_SYS_NICE "
        "(`sudo setcap cap_sys_nice,cap_ipc_lock+ep tandem`).\n",
        p_.fifo_priority, std::strerror(setup_.fifo_errno), p_.fifo_priority);
  for (const auto& g : groups_) {
    const std::string group = fmt::format("rate group {} (every {} periods, {:.4g} Hz)", g->name(),
                                          g->schedule().divisor, 1.0 / g->period());
    if (g->fifo_priority_asked() == 0)
      m += group + ": normal scheduling (SCHED_FIFO not asked for).\n";
    else if (g->fifo())
      m += fmt::format("{}: SCHED_FIFO priority {}.\n", group, g->fifo_priority_asked());
    else
      m += fmt::format("{}: SCHED_FIFO priority {} refused: {}; normal priority.\n", group,
                       g->fifo_priority_asked(), std::strerror(g->fifo_errno()));
  }
  return m;
}

void RealtimeExecutor::trip(double late_s, double time) noexcept {
  if (tripped_.load(std::memory_order_relaxed)) return;
  held_q_ = command_.q_set;  // the last command written
  tripped_.store(true, std::memory_order_release);
  events_.add(time, "watchdog_stop", "period late beyond margin", late_s);
}

double RealtimeExecutor::cell_time(Status read_status) noexcept {
  double t = static_cast<double>(index_) * period_s_;  // clock pacing: the grid, exactly
  if (pacing_ == Pacing::driver) {
    const double next = have_time_ ? last_time_ + period_s_ : t;
    // ok, or invalid_input with fresh data (a late, lost-before or restarted packet).
    const bool fresh = read_status == Status::ok || read_status == Status::invalid_input;
    if (!fresh) {
      // No data: the controller's clock is unknown; the time stands (its next stamp says).
      t = have_time_ ? last_time_ : next;
    } else {
      const std::int64_t stamp = measurement_.stamp_ns;
      const std::int64_t gap = stamp - last_stamp_ns_;  // from the last fresh stamp
      if (have_stamp_ && gap > 0 && gap <= max_stamp_gap_ns_) {
        t = static_cast<double>(stamp - stamp0_ns_) * 1e-9;
      } else {
        // The first stamp, a repeat, a restart (back) or a jump far ahead: on from the grid.
        t = next;
        stamp0_ns_ = stamp - std::llround(t * 1e9);
        have_stamp_ = true;
      }
      last_stamp_ns_ = stamp;
    }
  }
  last_time_ = t;
  have_time_ = true;
  return t;
}

void RealtimeExecutor::run_one_period() noexcept {
  Cycle c;
  c.index = index_;
  c.period = period_s_;
  const std::int64_t read_start = pacing_ == Pacing::driver ? monotonic_now_ns() : 0;
  c.read_status = driver_.read(measurement_);
  if (pacing_ == Pacing::driver) {
    read_done_ns_ = monotonic_now_ns();  // the packet's arrival, near enough
    // A failed read that did not wait (no socket, an error, a flood): it did not pace us.
    read_returned_early_ =
        c.read_status != Status::ok && read_done_ns_ - read_start < period_ns_ / 2;
  }
  c.fault = c.read_status == Status::ok ? DriverFault::none : driver_.fault();
  c.time = cell_time(c.read_status);
  c.measurement = &measurement_;
  c.command = &command_;
  c.events = &events_;
  pipeline_.run(c);
  if (tripped_.load(std::memory_order_relaxed)) {
    command_.stop = true;
    command_.q_set = held_q_;
  }
  driver_.write(command_);
  for (RecorderTap& r : recorders_) {
    // The writer fell behind and a stage's row found the ring full: once a run (the count
    // says the rest).
    const std::uint64_t dropped = r.writer->recorder().dropped() - r.dropped_at_start;
    if (dropped > 0 && !r.drop_logged) {
      events_.add(c.time, "recorder_drop", "ring full: the writer fell behind",
                  static_cast<double>(dropped));
      r.drop_logged = true;
    }
  }
  ++index_;
  periods_.fetch_add(1, std::memory_order_relaxed);
}

void RealtimeExecutor::loop() noexcept {
  apply_privileges();
  prefault_stack();
  // The deadline grid is set before start() returns, so the rate groups align with it.
  const std::int64_t first = monotonic_now_ns() + period_ns_;
  if (pacing_ == Pacing::clock) first_deadline_ns_.store(first, std::memory_order_release);
  ready_.store(true, std::memory_order_release);

  if (pacing_ == Pacing::clock) {
    std::int64_t deadline = first;
    while (!stop_requested_.load(std::memory_order_acquire)) {
      sleep_until_ns(deadline);
      const std::int64_t late = monotonic_now_ns() - deadline;
      jitter_.add(late);
      if (late > margin_ns_) trip(static_cast<double>(late) * 1e-9, static_cast<double>(index_) * period_s_);
      run_one_period();
      const std::int64_t end = monotonic_now_ns();
      const std::int64_t next = deadline + period_ns_;
      if (end > next) {
        // Work ended after the next deadline: one overrun; skip to the first deadline still
        // ahead, counting each deadline passed once.
        const std::int64_t over = end - next;
        const std::int64_t skipped = deadlines_passed(next, end, period_ns_);
        overruns_.fetch_add(1, std::memory_order_relaxed);
        missed_.fetch_add(static_cast<std::uint64_t>(skipped), std::memory_order_relaxed);
        events_.add(last_time_, "overrun", "", static_cast<double>(over) * 1e-9);
        if (over > margin_ns_ && !tripped_.load(std::memory_order_relaxed)) {
          trip(static_cast<double>(over) * 1e-9, last_time_);  // the period that overran
          command_.stop = true;  // at once: the robot must not wait for the next period
          driver_.write(command_);
        }
        deadline = next + skipped * period_ns_;
      } else {
        deadline = next;
      }
    }
  } else {
    // The driver's read() waits for the packet: lateness is how much longer than one period the
    // packet took; an overrun is work that ended after the next packet was due.
    std::int64_t previous = -1;
    while (!stop_requested_.load(std::memory_order_acquire)) {
      run_one_period();
      if (read_returned_early_ && previous >= 0) {
        // Pace ourselves: never spin at SCHED_FIFO on a read that fails at once.
        sleep_until_ns(previous + period_ns_);
        read_done_ns_ = std::max(read_done_ns_, previous + period_ns_);
      }
      const std::int64_t start = read_done_ns_, end = monotonic_now_ns();
      if (previous >= 0) {
        const std::int64_t late = start - previous - period_ns_;
        jitter_.add(late);
        if (late > margin_ns_) trip(static_cast<double>(late) * 1e-9, last_time_);
      }
      previous = start;
      const std::int64_t over = end - start - period_ns_;
      if (over > 0) {
        overruns_.fetch_add(1, std::memory_order_relaxed);
        missed_.fetch_add(static_cast<std::uint64_t>(over / period_ns_ + 1),
                          std::memory_order_relaxed);
        events_.add(last_time_, "overrun", "", static_cast<double>(over) * 1e-9);
        if (over > margin_ns_) trip(static_cast<double>(over) * 1e-9, last_time_);
      }
    }
  }
}

}  // namespace tandem::runtime
