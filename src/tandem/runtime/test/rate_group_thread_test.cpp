// Rate groups of the RealtimeExecutor on real threads: a 30 Hz group beside the 1 kHz loop.
#include "tandem/runtime/rate_group_thread.hpp"

#include <pthread.h>
#include <sched.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <thread>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/runtime/fake_driver.hpp"
#include "tandem/runtime/latest.hpp"
#include "tandem/runtime/monotonic_clock.hpp"
#include "tandem/runtime/realtime_executor.hpp"
#include "tandem/runtime/spsc_ring.hpp"

namespace tandem::runtime {
namespace rate_group_thread_test {

constexpr int kDof = 6;

/// What the group publishes: every field carries its sequence number, so a value mixed from two
/// writes (a torn read) shows at once. 1 KiB, so a copy takes long enough to be caught in.
struct Published {
  std::array<std::uint64_t, 128> field{};
  void set(std::uint64_t seq) { field.fill(seq); }
  bool whole() const {
    for (std::uint64_t f : field)
      if (f != field[0]) return false;
    return true;
  }
};

/// Which thread ran a stage, and how it was scheduled (read from the thread itself).
struct ThreadSeen {
  pthread_t id{};
  int policy = -1, priority = -1;
  void take() {
    id = pthread_self();
    sched_param sp{};
    pthread_getschedparam(id, &policy, &sp);
    priority = sp.sched_priority;
  }
};

/// The 30 Hz side. Each run publishes a burst of values (new sequence numbers, for 2 ms), so
/// the base loop's reads overlap the writes: a mailbox that is not a whole-value triple buffer
/// tears. It also pushes its run index as an event.
class Publisher final : public Stage {
 public:
  Publisher(Latest<Published>& box, SpscRing<std::int64_t>& events) : box_(box), events_(events) {}
  const char* name() const noexcept override { return "publisher"; }
  void update(Cycle& c) noexcept override {
    if (c.index == 0) thread.take();
    if (c.measurement != nullptr || c.command != nullptr) saw_driver = true;
    period = c.period;
    const std::int64_t until = monotonic_now_ns() + 2'000'000;
    do {
      written.store(++seq_, std::memory_order_release);  // before the value can be read
      value_.set(seq_);
      box_.write(value_);
    } while (monotonic_now_ns() < until);
    events_.push(c.index);
  }
  std::atomic<std::uint64_t> written{0};  // the newest sequence number written (or being)
  ThreadSeen thread;
  bool saw_driver = false;
  double period = 0.0;

 private:
  Latest<Published>& box_;
  SpscRing<std::int64_t>& events_;
  Published value_;
  std::uint64_t seq_ = 0;
};

/// The 1 kHz side: reads the mailbox and the event ring every period and checks what it got
/// against what the group can have written; counts the loop thread's allocations (the malloc
/// guard counts per thread: it stays open from one period's stage to the next, so it sees the
/// executor's own work too; read only on the loop thread, which the count belongs to).
class Reader final : public Stage {
 public:
  Reader(Latest<Published>& box, SpscRing<std::int64_t>& events, const Publisher& publisher)
      : box_(box), events_(events), publisher_(publisher) {}
  const char* name() const noexcept override { return "reader"; }
  void update(Cycle& c) noexcept override {
    if (guard_) allocations += guard_->count();  // the executor's work since the last period
    guard_.emplace();
    if (c.index == 0) thread.take();
    const bool fresh = box_.read(value_);
    const std::uint64_t seq = value_.field[0];
    if (!value_.whole()) ++torn;
    // The initial value only before the first write; afterwards one the group wrote.
    if (seq > publisher_.written.load(std::memory_order_acquire) || (seq == 0 && fresh))
      ++never_written;
    if (seq < last_seq_ || (fresh && seq == last_seq_)) ++out_of_order;
    fresh_reads += fresh;
    last_seq_ = seq;
    std::int64_t e = 0;
    while (events_.pop(e)) {
      if (e != next_event) ++events_out_of_order;
      next_event = e + 1;
    }
    allocations += guard_->count();
    ++periods;
  }
  // Written by the loop thread, read after stop().
  std::uint64_t torn = 0, never_written = 0, out_of_order = 0, fresh_reads = 0, periods = 0;
  std::int64_t next_event = 0, events_out_of_order = 0;
  long allocations = 0;
  ThreadSeen thread;

 private:
  Latest<Published>& box_;
  SpscRing<std::int64_t>& events_;
  const Publisher& publisher_;
  Published value_;
  std::uint64_t last_seq_ = 0;
  std::optional<MallocGuard> guard_;
};

RealtimeExecutorParams params(int fifo_priority) {
  RealtimeExecutorParams p;
  p.lock_memory = false;  // MCL_FUTURE would cap every later allocation of the test process
  p.fifo_priority = fifo_priority;
  p.watchdog_margin = 0.5;  // no stop on this shared machine's preemptions
  return p;
}

FakeDriverParams fake() {
  FakeDriverParams p;
  p.dof = kDof;
  p.period = 0.001;
  p.q_start = JointVec::Zero(kDof);
  return p;
}

// About 1 s of a 1 kHz FakeDriver loop with a 30 Hz group (divisor 33) on real threads: the
// group ran once per 33 base periods of the run (within 2, counting the deadlines either
// skipped), on a thread of its own below the loop's SCHED_FIFO priority when that is granted;
// every value the loop read is whole, one the group wrote, never older than the one before;
// every event arrived once, in order; and the loop thread allocated nothing.
TEST(RateGroupThread, RunsA30HzGroupBesideThe1kHzLoopThroughTheMailboxes) {
  FakeDriver driver(fake());
  Latest<Published> box;
  SpscRing<std::int64_t> events(64);
  Publisher publisher(box, events);
  Reader reader(box, events, publisher);
  Pipeline base, tracking;
  base.add(reader);
  tracking.add(publisher);
  RealtimeExecutor exec(driver, base, params(30));  // SCHED_FIFO 30 where permitted
  RateGroupParams g;
  g.name = "tracking";
  g.period = 1.0 / 30.0;
  ASSERT_EQ(exec.add_rate_group(tracking, g), 0u);
  ASSERT_EQ(exec.rate_group(0).schedule().divisor, 33);

  exec.start(JointVec::Zero(kDof));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  exec.stop();
  const RateGroupThread& group = exec.rate_group(0);

  // Runs: on the loop's grid, one per 33 base deadlines (ran or skipped).
  const double base_deadlines = static_cast<double>(exec.periods() + exec.missed_periods());
  const double group_deadlines = static_cast<double>(group.periods() + group.missed_periods());
  EXPECT_NEAR(group_deadlines, base_deadlines / 33.0, 2.0);
  // About 30 and 1000 in 1 s; fewer when this shared machine preempts the threads.
  EXPECT_GE(group.periods(), 15u);
  EXPECT_GE(exec.periods(), 300u);
  EXPECT_EQ(group.jitter().count(), group.periods());
  EXPECT_DOUBLE_EQ(publisher.period, 0.033);
  EXPECT_FALSE(publisher.saw_driver);

  // The mailbox: whole values the group wrote, in order; fresh about once per group run.
  EXPECT_EQ(reader.torn, 0u);
  EXPECT_EQ(reader.never_written, 0u);
  EXPECT_EQ(reader.out_of_order, 0u);
  EXPECT_GE(reader.fresh_reads, group.periods() / 2);
  // The events: every run's once, in order (the last ones still in the ring after the stop).
  std::int64_t e = 0;
  while (events.pop(e)) {
    if (e != reader.next_event) ++reader.events_out_of_order;
    reader.next_event = e + 1;
  }
  EXPECT_EQ(reader.events_out_of_order, 0);
  EXPECT_EQ(reader.next_event, static_cast<std::int64_t>(group.periods()));
  EXPECT_EQ(events.dropped(), 0u);

  // Two threads; the group below the loop when SCHED_FIFO was granted.
  EXPECT_FALSE(pthread_equal(reader.thread.id, publisher.thread.id));
  if (exec.setup().fifo) {
    EXPECT_EQ(reader.thread.policy, SCHED_FIFO);
    EXPECT_EQ(reader.thread.priority, 30);
    EXPECT_TRUE(group.fifo());
    EXPECT_EQ(publisher.thread.policy, SCHED_FIFO);
    EXPECT_EQ(publisher.thread.priority, 20);  // the default: 10 below the loop
  } else {
    EXPECT_EQ(reader.thread.policy, SCHED_OTHER);
  }
  EXPECT_NE(exec.setup_message().find("rate group tracking (every 33 periods"), std::string::npos);
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) * 1e-3; };
  std::printf(
      "loop: %llu periods, lateness p50/p99/max %.0f/%.0f/%.0f us, %llu overruns; group: %llu "
      "runs, lateness p50/p99/max %.0f/%.0f/%.0f us, %llu overruns; %llu fresh reads; fifo %d\n",
      static_cast<unsigned long long>(exec.periods()), us(exec.jitter().quantile(0.5)),
      us(exec.jitter().quantile(0.99)), us(exec.jitter().max()),
      static_cast<unsigned long long>(exec.overruns()),
      static_cast<unsigned long long>(group.periods()), us(group.jitter().quantile(0.5)),
      us(group.jitter().quantile(0.99)), us(group.jitter().max()),
      static_cast<unsigned long long>(group.overruns()),
      static_cast<unsigned long long>(reader.fresh_reads), exec.setup().fifo ? 1 : 0);

  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  EXPECT_EQ(reader.periods, exec.periods());
  EXPECT_EQ(reader.allocations, 0) << "the 1 kHz thread allocated";
}

TEST(RateGroupThread, AsksForAPriorityBelowTheLoopsOnly) {
  FakeDriver driver(fake());
  Pipeline base, slow;
  RealtimeExecutor fifo(driver, base, params(80));
  RateGroupParams g;
  g.divisor = 10;
  g.fifo_priority = 80;
  EXPECT_THROW(fifo.add_rate_group(slow, g), ConfigError);
  g.fifo_priority = 79;
  EXPECT_EQ(fifo.add_rate_group(slow, g), 0u);
  g.fifo_priority = -1;
  fifo.add_rate_group(slow, g);
  EXPECT_EQ(fifo.rate_group(1).fifo_priority_asked(), 70);
  RealtimeExecutor normal(driver, base, params(0));
  g.fifo_priority = 10;  // would preempt a loop that is not SCHED_FIFO
  EXPECT_THROW(normal.add_rate_group(slow, g), ConfigError);
  g.fifo_priority = -1;
  normal.add_rate_group(slow, g);
  EXPECT_EQ(normal.rate_group(0).fifo_priority_asked(), 0);
}

}  // namespace rate_group_thread_test
}  // namespace tandem::runtime
