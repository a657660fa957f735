#include "tandem/app/scheduler_link.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "tandem/runtime/dds_wire.hpp"

namespace tandem::app {

namespace {
using Clock = std::chrono::steady_clock;

}  // namespace

runtime::DdsQosSpec scheduler_link_qos(const NodeOptions& o) {
  runtime::DdsQosSpec q;
  q.reliability = runtime::DdsReliability::reliable;
  // Lock-step: one report in flight. Real time: the cell may report every period (at --pace
  // times 1 kHz) and a keep-last reader that falls behind by the depth loses the oldest: a lost
  // task end or dispatch would stall the cell, so 4096 (0.7 s at 6 kHz).
  q.depth = o.lockstep ? 16 : 4096;
  q.lease = o.lease;
  return q;
}

tandem_msgs_msg_dds__CellReport_ encode(const CellReport& r, int seed, bool end) noexcept {
  tandem_msgs_msg_dds__CellReport_ w{};
  w.clock = runtime::to_ros_time(r.time);
  w.time = r.time;
  w.index = r.index;
  w.run = static_cast<std::uint32_t>(r.run);
  w.seed = seed;
  w.begin = r.begin;
  w.person_left = r.person_left;
  w.person_finished = r.person_finished;
  w.robot_finished = r.robot_finished;
  w.sample = r.sample;
  for (int k = 0; k < 3; ++k) w.hand[k] = r.hand[k];
  w.person_idle = r.person_idle;
  w.timeout = r.timeout;
  w.end = end;
  w.resync = r.resync;
  w.cycle = static_cast<std::uint32_t>(r.cycle);
  w.cycle_start = r.cycle_start;
  w.person_gone = r.person_gone;
  w.person_task = r.person_task;
  w.person_start = r.person_start;
  w.robot_task = r.robot_task;
  w.robot_start = r.robot_start;
  // Cyclone only reads the sequences while it serialises: the report's own arrays.
  const auto n = static_cast<std::uint32_t>(std::clamp(r.done_count, 0, CellReport::kMaxDone));
  w.done_tasks._maximum = w.done_tasks._length = n;
  w.done_tasks._buffer = const_cast<std::int32_t*>(r.done_task.data());
  w.done_workers._maximum = w.done_workers._length = n;
  w.done_workers._buffer = const_cast<std::int32_t*>(r.done_worker.data());
  return w;
}

void decode(const tandem_msgs_msg_dds__CellReport_& w, CellReport& r) noexcept {
  r = CellReport{};
  r.time = w.time;
  r.index = w.index;
  r.run = static_cast<int>(w.run);
  r.begin = w.begin;
  r.person_left = w.person_left;
  r.person_finished = w.person_finished;
  r.robot_finished = w.robot_finished;
  r.sample = w.sample;
  r.hand = Vec3(w.hand[0], w.hand[1], w.hand[2]);
  r.person_idle = w.person_idle;
  r.timeout = w.timeout;
  r.resync = w.resync;
  r.cycle = static_cast<int>(w.cycle);
  r.cycle_start = w.cycle_start;
  r.person_gone = w.person_gone;
  r.person_task = w.person_task;
  r.person_start = w.person_start;
  r.robot_task = w.robot_task;
  r.robot_start = w.robot_start;
  const std::uint32_t n = std::min({w.done_tasks._length, w.done_workers._length,
                                    static_cast<std::uint32_t>(CellReport::kMaxDone)});
  r.done_count = static_cast<int>(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    r.done_task[k] = w.done_tasks._buffer[k];
    r.done_worker[k] = w.done_workers._buffer[k];
  }
}

tandem_msgs_msg_dds__SchedulerAnswer_ encode(const CellAnswer& a, int run) noexcept {
  tandem_msgs_msg_dds__SchedulerAnswer_ w{};
  w.index = a.index;
  w.run = static_cast<std::uint32_t>(run);
  w.sampled = a.sampled;
  w.sample_ok = a.sample_ok;
  w.predicted_end = a.predicted_end;
  w.person_task = a.person_task;
  w.person_out_of_order = a.person_out_of_order;
  w.person_out_of_plan = a.person_out_of_plan;
  w.robot_task = a.robot_task;
  w.robot_out_of_order = a.robot_out_of_order;
  w.replan = a.replan;
  w.replan_time = a.replan_record.time;
  w.replan_seconds = a.replan_record.seconds;
  w.replan_gap = a.replan_record.gap;
  w.replan_proven = a.replan_record.proven;
  w.replan_applied = a.replan_record.applied;
  w.replan_cycle = a.replan_record.cycle;
  w.cycle_ended = a.cycle_ended;
  w.cycle_completed = a.cycle_completed;
  w.next_index = a.next_index;
  return w;
}

void decode(const tandem_msgs_msg_dds__SchedulerAnswer_& w, CellAnswer& a) noexcept {
  a = CellAnswer{};
  a.index = w.index;
  a.sampled = w.sampled;
  a.sample_ok = w.sample_ok;
  a.predicted_end = w.predicted_end;
  a.person_task = w.person_task;
  a.person_out_of_order = w.person_out_of_order;
  a.person_out_of_plan = w.person_out_of_plan;
  a.robot_task = w.robot_task;
  a.robot_out_of_order = w.robot_out_of_order;
  a.replan = w.replan;
  a.replan_record.time = w.replan_time;
  a.replan_record.seconds = w.replan_seconds;
  a.replan_record.gap = w.replan_gap;
  a.replan_record.proven = w.replan_proven;
  a.replan_record.applied = w.replan_applied;
  a.replan_record.cycle = w.replan_cycle;
  a.cycle_ended = w.cycle_ended;
  a.cycle_completed = w.cycle_completed;
  a.next_index = w.next_index;
}

SchedulerNodeLink::SchedulerNodeLink(const runtime::DdsParticipant& participant,
                                     const NodeOptions& o, int seed)
    : o_(o),
      seed_(seed),
      reports_(std::make_unique<runtime::DdsWriter>(participant, tandem_msgs_msg_dds__CellReport__desc,
                                                    kNodeCellReportTopic, scheduler_link_qos(o))),
      answers_(std::make_unique<runtime::DdsReader>(participant, tandem_msgs_msg_dds__SchedulerAnswer__desc,
                                                    kNodeSchedulerAnswerTopic, scheduler_link_qos(o))) {
  if (o.lockstep) return;
  report_ring_ = std::make_unique<runtime::SpscRing<CellReport>>(256);
  answer_ring_ = std::make_unique<runtime::SpscRing<CellAnswer>>(256);
  writer_ = std::thread([this] { write_loop(); });
  reader_ = std::thread([this] { read_loop(); });
}

SchedulerNodeLink::~SchedulerNodeLink() {
  stop_.store(true, std::memory_order_release);
  signal_.fetch_add(1, std::memory_order_release);
  signal_.notify_one();
  answers_->wake();
  if (writer_.joinable()) writer_.join();
  if (reader_.joinable()) reader_.join();
  if (watcher_.joinable()) watcher_.join();
}

void SchedulerNodeLink::write_loop() {
  CellReport r;
  for (;;) {
    const std::uint32_t seen = signal_.load(std::memory_order_acquire);
    while (report_ring_->pop(r)) {
      const auto w = encode(r, seed_);
      reports_->write(&w);  // no reader (the scheduler gone): Cyclone drops it
    }
    if (stop_.load(std::memory_order_acquire)) return;
    signal_.wait(seen, std::memory_order_acquire);
  }
}

void SchedulerNodeLink::read_loop() {
  CellAnswer a;
  while (!stop_.load(std::memory_order_acquire))
    answers_->take(
        [&](const void* p) {
          decode(*static_cast<const tandem_msgs_msg_dds__SchedulerAnswer_*>(p), a);
          answered_.fetch_add(1, std::memory_order_relaxed);
          resync_.store(false, std::memory_order_release);  // a (new) scheduler answers: it has the state
          if (!answer_ring_->push(a)) answer_drops_.fetch_add(1, std::memory_order_relaxed);
        },
        0.1);
}

void SchedulerNodeLink::watch_loop() {
  bool alive = true;  // wait_for_scheduler() saw it
  while (!stop_.load(std::memory_order_acquire)) {
    const bool now = answers_->writers_alive() > 0 && reports_->matched() > 0;
    if (now != alive) {
      alive = now;
      const std::size_t k = event_count_.load(std::memory_order_relaxed);
      if (k < events_.size()) {
        events_[k] = {last_time_.load(std::memory_order_relaxed), !now};
        event_count_.store(k + 1, std::memory_order_release);
      }
      if (now) resync_.store(true, std::memory_order_release);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool SchedulerNodeLink::poll(CellAnswer& a) noexcept {
  return answer_ring_ && answer_ring_->pop(a);
}

bool SchedulerNodeLink::resync_wanted(double now) noexcept {
  last_time_.store(now, std::memory_order_relaxed);  // the watcher's clock
  // Until an answer comes: a report written before the new scheduler's reader had matched this
  // writer is not delivered to it (volatile), so the state is sent again every 200 periods.
  if (!resync_.load(std::memory_order_acquire)) {
    since_resync_ = -1;
    return false;
  }
  if (since_resync_ >= 0 && ++since_resync_ < 200) return false;
  since_resync_ = 0;
  ++resyncs_sent_;
  return true;
}

bool SchedulerNodeLink::exchange(const CellReport& r, CellAnswer& a) noexcept {
  if (failed_) return false;
  if (report_ring_) {  // real time: to the writer thread; the answer comes through poll()
    ++exchanges_;
    report_ring_->push(r);  // full: dropped and counted
    signal_.fetch_add(1, std::memory_order_release);
    signal_.notify_one();  // a futex wake only when the thread sleeps
    return false;
  }
  const auto fail = [&](const char* what) {
    failed_ = true;
    std::snprintf(failure_.data(), failure_.size(),
                  "lock-step: %s for t = %.3f s (period %lld, run %d) within %g s", what, r.time,
                  static_cast<long long>(r.index), r.run, o_.answer_timeout);
    return false;
  };
  const auto w = encode(r, seed_);
  if (!reports_->write(&w)) return fail("the report could not be written");
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(o_.answer_timeout));
  bool found = false;
  while (!found && Clock::now() < deadline)
    answers_->take(
        [&](const void* p) {
          const auto& s = *static_cast<const tandem_msgs_msg_dds__SchedulerAnswer_*>(p);
          if (found || s.index != r.index || static_cast<int>(s.run) != r.run) {
            ++stale_;
            return;
          }
          decode(s, a);
          found = true;
        },
        0.05);
  if (!found) return fail("no answer from the scheduler node");
  const double waited = std::chrono::duration<double>(Clock::now() - start).count();
  wait_total_ += waited;
  wait_max_ = std::max(wait_max_, waited);
  ++exchanges_;
  return true;
}

void SchedulerNodeLink::wait_for_scheduler() {
  const auto end = Clock::now() + std::chrono::duration<double>(o_.wait);
  const auto missing = [&]() -> std::string {
    if (reports_->matched() == 0) return "a reader of rt/tandem/cell_report";
    if (answers_->matched() == 0) return "a writer of rt/tandem/scheduler_answer";
    return "";
  };
  for (std::string m = missing(); !m.empty(); m = missing()) {
    if (Clock::now() > end)
      throw std::runtime_error(fmt::format(
          "tandem node control: no scheduler node within {:g} s ({} missing; is `tandem node "
          "scheduler` running on the same domain{}?)",
          o_.wait, m, o_.lockstep ? " with --lockstep" : ""));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Real time: from now on a loss is one (and its return a resync).
  if (!o_.lockstep && !watcher_.joinable()) watcher_ = std::thread([this] { watch_loop(); });
}

void SchedulerNodeLink::end() {
  if (report_ring_) {  // the writer thread's reports first
    stop_.store(true, std::memory_order_release);
    signal_.fetch_add(1, std::memory_order_release);
    signal_.notify_one();
    if (writer_.joinable()) writer_.join();
  }
  CellReport r;
  const auto w = encode(r, seed_, true);
  reports_->write(&w);
  // Reliable: give the scheduler node the end before this process (and its writer) goes.
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  while (reports_->matched() > 0 && Clock::now() < deadline)
    if (dds_wait_for_acks(reports_->handle(), DDS_MSECS(100)) == DDS_RETCODE_OK) break;
}

nlohmann::json SchedulerNodeLink::summary() const {
  if (report_ring_) {
    nlohmann::json ev = nlohmann::json::array();
    const std::size_t n = event_count_.load(std::memory_order_acquire);
    for (std::size_t k = 0; k < n; ++k) ev.push_back({{"t", events_[k].time}, {"lost", events_[k].lost}});
    return {{"mode", "realtime"},
            {"lease_s", o_.lease},
            {"reports", exchanges_},
            {"reports_dropped", report_ring_->dropped()},
            {"answers", answered_.load()},
            {"answers_dropped", answer_drops_.load()},
            {"resyncs_sent", resyncs_sent_},
            {"events", ev}};
  }
  nlohmann::json j = {{"mode", "lockstep"},
                      {"lease_s", o_.lease},
                      {"exchanges", exchanges_},
                      {"stale_answers", stale_},
                      {"answer_wait_mean_ms", exchanges_ ? 1e3 * wait_total_ / static_cast<double>(exchanges_) : 0.0},
                      {"answer_wait_max_ms", 1e3 * wait_max_}};
  if (failed_) j["failure"] = failure();
  return j;
}

}  // namespace tandem::app
