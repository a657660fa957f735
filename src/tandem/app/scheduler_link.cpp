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
  q.depth = 16;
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
}

tandem_msgs_msg_dds__SchedulerAnswer_ encode(const CellAnswer& a, int run) noexcept {
  tandem_msgs_msg_dds__SchedulerAnswer_ w{};
  w.index = a.index;
  w.run = static_cast<std::uint32_t>(run);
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
                                                    kNodeSchedulerAnswerTopic, scheduler_link_qos(o))) {}

bool SchedulerNodeLink::exchange(const CellReport& r, CellAnswer& a) noexcept {
  if (failed_) return false;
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

void SchedulerNodeLink::wait_for_scheduler() const {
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
          "scheduler` running on the same domain with --lockstep?)",
          o_.wait, m));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void SchedulerNodeLink::end() {
  CellReport r;
  const auto w = encode(r, seed_, true);
  reports_->write(&w);
  // Reliable: give the scheduler node the end before this process (and its writer) goes.
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  while (reports_->matched() > 0 && Clock::now() < deadline)
    if (dds_wait_for_acks(reports_->handle(), DDS_MSECS(100)) == DDS_RETCODE_OK) break;
}

nlohmann::json SchedulerNodeLink::summary() const {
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
