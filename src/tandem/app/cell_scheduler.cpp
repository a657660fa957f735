#include "tandem/app/cell_scheduler.hpp"

#include <algorithm>

#include "tandem/core/config.hpp"

namespace tandem::app {

using scheduling::WorkerKind;

CellScheduler::CellScheduler(const scheduling::TaskModel& m, const CellAssemblyScenario& ca,
                             scheduling::Method method, int method_index,
                             const scheduling::Schedule& plan,
                             std::vector<std::unique_ptr<scheduling::OeDtw>> predictors,
                             runtime::WorkerLane& lane, std::uint64_t seed,
                             runtime::CellEventPublisher* schedules, int poll_every)
    : m_(m),
      ca_(ca),
      method_(method),
      method_index_(method_index),
      plan_(plan),
      coord_(m, std::move(predictors)),
      lane_(lane),
      schedules_(schedules),
      job_(m, ca.replan),
      poll_every_(std::max(1, poll_every)),
      rng_(seed) {
  if (m.worker_count() != 2 || m.workers[0].kind == m.workers[1].kind)
    throw ConfigError(m.source_file, "workers", std::to_string(m.worker_count()),
                      "one person and one robot");
  human_ = m.workers[0].kind == WorkerKind::human ? 0 : 1;
  robot_ = 1 - human_;
  coord_.begin_cycle(plan, method, 0.0);
  job_.ctx = coord_.replan_context(0.0);  // sizes the job's vectors once
  job_.incumbent = plan;
}

void CellScheduler::publish(const scheduling::Schedule& s, double offset, double now) noexcept {
  if (!schedules_) return;
  record_.time = now;
  record_.revision = ++revision_;
  record_.method = method_index_;
  record_.cycle = done_cycles_ + 1;
  record_.count = 0;
  for (const auto& list : s.by_worker)
    for (const auto& e : list)
      if (record_.count < runtime::ScheduleRecord::kMaxEntries)
        record_.entries[static_cast<std::size_t>(record_.count++)] = {e.task, e.worker,
                                                                      e.start + offset, e.end + offset};
  schedules_->push(record_);
}

void CellScheduler::begin_cycle(double now) noexcept {
  coord_.begin_cycle(plan_, method_, now);
  job_posted_ = false;  // an answer still on the lane belongs to the last cycle: dropped
  if (gone_) coord_.person_left(human_, now);
  publish(plan_, now, now);  // the plan's times are from the cycle's start
}

void CellScheduler::resync(const CellReport& r) noexcept {
  // The cycle as the cell has it: its plan, the tasks done (out of plan too: task_started takes
  // a task out of every queue), the running ones; the person gone. The lane's job is dropped.
  done_cycles_ = r.cycle;
  gone_ = r.person_gone;
  drawn_ = false;
  begin_cycle(r.cycle_start);
  for (int k = 0; k < r.done_count; ++k) {
    const int w = r.done_worker[static_cast<std::size_t>(k)];
    coord_.task_started(w, r.done_task[static_cast<std::size_t>(k)], r.cycle_start);
    coord_.task_finished(w, r.cycle_start);
  }
  if (r.person_task >= 0 && !gone_) coord_.task_started(human_, r.person_task, r.person_start);
  if (r.robot_task >= 0) coord_.task_started(robot_, r.robot_task, r.robot_start);
  // The re-plans in force before are lost with the old process: layer 1 plans the rest of the
  // cycle from this state (the static plan keeps the plan, as it does anyway).
  replan_now_ = method_ != scheduling::Method::static_plan;
}

void CellScheduler::step(const CellReport& r, CellAnswer& a) noexcept {
  a = CellAnswer{};
  a.index = r.index;
  a.sampled = r.sample;
  const double now = r.time;
  if (r.resync) resync(r);
  if (r.begin) begin_cycle(now);
  if (done()) return;
  // What the workers did, in the order the cell saw it.
  if (r.person_left) {
    gone_ = true;
    coord_.person_left(human_, now);  // the task in hand is pending again, layer 1 re-plans
  }
  if (r.person_finished) coord_.task_finished(human_, now);
  if (r.robot_finished) coord_.task_finished(robot_, now);
  if (r.sample && coord_.hand_sample(human_, r.hand, now) == Status::ok) {
    a.sample_ok = true;
    a.predicted_end = coord_.running(human_).predicted_end;
  }
  // Layer 1 on the worker lane: an answer in, a request out.
  if (job_posted_ && job_.done()) {
    job_posted_ = false;
    CellReplan& rp = a.replan_record;
    a.replan = true;
    rp.time = job_.requested;
    rp.seconds = job_.result.seconds;
    rp.gap = job_.result.relative_gap;
    rp.proven = job_.result.proven_optimal;
    rp.cycle = done_cycles_;
    rp.applied = !job_.failed() && coord_.apply_plan(job_.result.schedule);
    if (rp.applied) publish(job_.result.schedule, 0.0, now);  // a re-plan's times are cell time
    job_.reset();
  }
  if (!job_posted_ && !job_.busy() && (coord_.replan_requested() || replan_now_)) {
    if (job_.done()) job_.reset();  // a dropped answer of the last cycle
    job_.ctx = coord_.replan_context(now);  // same sizes: no allocation
    job_.requested = now;
    job_posted_ = lane_.post(job_);
    if (job_posted_) replan_now_ = false;
    if (job_posted_) job_ready_ = r.index + 1 + lane_.latency_periods();
  }
  // Dispatch the idle workers: the person first (who may take a robot task that just became
  // ready before the robot does).
  if (!gone_ && coord_.running(human_).task < 0 && r.person_idle) {
    const scheduling::Dispatch d = coord_.next_dispatch(human_, now);
    if (d.task >= 0) {
      coord_.task_started(human_, d.task, now);
      a.person_task = d.task;
      a.person_out_of_order = d.out_of_order;
      drawn_ = false;
    } else if (const int i = coord_.out_of_plan_candidate(human_); !drawn_ && i >= 0) {
      // Nothing of their own ready: once per idle spell the person may take a robot task.
      drawn_ = true;
      if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < ca_.out_of_plan_probability) {
        coord_.out_of_plan(human_, i, now);
        a.person_task = i;
        a.person_out_of_plan = true;
        drawn_ = false;
      }
    }
  }
  if (coord_.running(robot_).task < 0) {
    const scheduling::Dispatch d = coord_.next_dispatch(robot_, now);
    if (d.task >= 0) {
      coord_.task_started(robot_, d.task, now);
      a.robot_task = d.task;
      a.robot_out_of_order = d.out_of_order;
    }
  }
  // The cycle's end (or given up when far beyond the plan).
  const bool all_done = coord_.tasks_left() == 0;
  if (all_done || r.timeout) {
    a.cycle_ended = true;
    a.cycle_completed = all_done;
    ++done_cycles_;
    if (!done()) begin_cycle(now);
  }
  // When the cell must ask even with nothing to report. After a period in which something
  // came in or went out: the next one (the state moved after the person's dispatch was decided).
  // A worker idle whose dispatch depends on the time: every period (the robot in two_layer,
  // dispatch_robot_task's gap; everyone in greedy). A person's dispatch does not (the queue's
  // front when ready): only a report or a change of person_idle moves it. The lane's job due,
  // or a request not yet on the lane: then.
  const bool active = r.begin || r.person_left || r.person_finished || r.robot_finished || r.sample ||
                      r.timeout || a.sample_ok || a.person_task >= 0 || a.robot_task >= 0 || a.replan ||
                      a.cycle_ended;
  const bool timed = coord_.method() != scheduling::Method::static_plan &&
                     coord_.running(robot_).task < 0 && coord_.present(robot_);
  const bool greedy_person = coord_.method() == scheduling::Method::greedy && !gone_ &&
                             coord_.running(human_).task < 0 && r.person_idle;
  if (active || coord_.replan_requested() || replan_now_) {
    a.next_index = r.index + 1;
  } else if (timed || greedy_person) {
    a.next_index = r.index + poll_every_;
  } else if (job_.busy() || job_posted_) {
    a.next_index = lane_.mode() == runtime::WorkerLane::Mode::thread ? r.index + 1 : job_ready_;
  }
}

}  // namespace tandem::app
