#include "tandem/runtime/rate_group_thread.hpp"

#include <cmath>

#include "tandem/runtime/monotonic_clock.hpp"
#include "tandem/runtime/rt_thread.hpp"

namespace tandem::runtime {

RateGroupThread::RateGroupThread(Pipeline& pipeline, const RateGroupParams& p,
                                 const RateSchedule& schedule, double base_period,
                                 int fifo_priority)
    : pipeline_(pipeline),
      name_(p.name),
      schedule_(schedule),
      base_period_(base_period),
      period_ns_(std::llround(schedule.period * 1e9)),
      base_period_ns_(std::llround(base_period * 1e9)),
      fifo_priority_(fifo_priority),
      jitter_(p.histogram_bin_ns, p.histogram_bins),
      events_(p.event_capacity) {}

RateGroupThread::~RateGroupThread() { stop(); }

void RateGroupThread::start(std::int64_t base_first_deadline_ns, bool loop_fifo) {
  if (running()) return;
  first_deadline_ns_ = base_first_deadline_ns + schedule_.phase * base_period_ns_;
  index_ = slot_ = 0;
  loop_fifo_ = loop_fifo;
  jitter_.clear();
  events_.clear();
  fifo_ = false;
  fifo_errno_ = 0;
  periods_ = overruns_ = missed_ = 0;
  stop_requested_ = false;
  ready_ = false;
  thread_ = std::thread([this] { loop(); });
  while (!ready_.load(std::memory_order_acquire)) std::this_thread::yield();
}

void RateGroupThread::stop() {
  if (!thread_.joinable()) return;
  request_stop();
  thread_.join();
}

void RateGroupThread::run_one_period() noexcept {
  Cycle c;
  c.index = index_;
  c.time = time_of(slot_);  // the deadline it runs for, skipped ones counted
  c.period = schedule_.period;
  c.events = &events_;
  pipeline_.run(c);
  ++index_;
  ++slot_;
  periods_.fetch_add(1, std::memory_order_relaxed);
}

void RateGroupThread::loop() noexcept {
  if (fifo_priority_ > 0 && loop_fifo_) {
    const int rc = request_fifo(fifo_priority_);
    fifo_ = rc == 0;
    fifo_errno_ = rc;
  }
  prefault_stack();
  ready_.store(true, std::memory_order_release);

  std::int64_t deadline = first_deadline_ns_;
  while (!stop_requested_.load(std::memory_order_acquire)) {
    sleep_until_ns(deadline);
    if (stop_requested_.load(std::memory_order_acquire)) break;
    jitter_.add(monotonic_now_ns() - deadline);
    run_one_period();
    const std::int64_t end = monotonic_now_ns();
    const std::int64_t next = deadline + period_ns_;
    if (end > next) {
      // As the base loop: one overrun, then the first deadline still ahead.
      const std::int64_t skipped = deadlines_passed(next, end, period_ns_);
      overruns_.fetch_add(1, std::memory_order_relaxed);
      missed_.fetch_add(static_cast<std::uint64_t>(skipped), std::memory_order_relaxed);
      events_.add(time_of(slot_ - 1), "overrun", name_, static_cast<double>(end - next) * 1e-9);
      deadline = next + skipped * period_ns_;
      slot_ += skipped;
    } else {
      deadline = next;
    }
  }
}

}  // namespace tandem::runtime
