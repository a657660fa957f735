#include "tandem/app/cell_production_stage.hpp"

#include <algorithm>
#include <cmath>

#include "tandem/core/config.hpp"

namespace tandem::app {

using scheduling::WorkerKind;
using runtime::TaskEventKind;

CellProductionStage::CellProductionStage(const scheduling::TaskModel& m,
                                         const CellAssemblyScenario& ca,
                                         const scheduling::Schedule& plan, CellSchedulerLink& link,
                                         sim::LivePerson& person, const SafetyStage& safety,
                                         model::SkeletonJoint hand, const PickPlaceSource& source,
                                         const double* reaction, double period, int method_index,
                                         runtime::CellEventPublisher* events)
    : m_(m),
      ca_(ca),
      makespan_(plan.makespan),
      link_(link),
      person_(person),
      safety_(safety),
      hand_(static_cast<std::size_t>(model::index(hand))),
      source_(source),
      reaction_(reaction),
      period_(period),
      method_index_(method_index),
      events_(events) {
  if (m.worker_count() != 2 || m.workers[0].kind == m.workers[1].kind)
    throw ConfigError(m.source_file, "workers", std::to_string(m.worker_count()),
                      "one person and one robot");
  human_ = m.workers[0].kind == WorkerKind::human ? 0 : 1;
  robot_ = 1 - human_;
  // Everything the loop fills, sized now: the cycles and their executed tasks (aborted ones
  // too), the re-plans, and the OE-DTW samples of one task (10 Hz for 10 minutes).
  const auto n = static_cast<std::size_t>(m.task_count());
  cycles_.resize(static_cast<std::size_t>(ca.cycles) + 1);
  for (CellCycle& c : cycles_) c.executed.reserve(4 * n);
  replans_.reserve(static_cast<std::size_t>(ca.cycles) * 4 * n + 16);
  task_samples_.reserve(6000);
}

void CellProductionStage::event(TaskEventKind kind, int task, int worker, double now) noexcept {
  if (events_) events_->push({now, task, worker, kind, method_index_, done_cycles_ + 1});
}

void CellProductionStage::begin_cycle(double now) noexcept {
  cycle_start_ = now;
  CellCycle& c = current();
  c.start = now;
  c.replans = 0;
  c.executed.clear();
  robot_busy_ = human_busy_ = 0.0;
}

void CellProductionStage::record(int worker, int task, double start, double end) noexcept {
  CellCycle& c = current();
  if (c.executed.size() == c.executed.capacity()) return;
  scheduling::ExecutedTask e;
  e.task = task;
  e.worker = worker;
  e.start = start - cycle_start_;
  e.end = end - cycle_start_;
  e.out_of_order = worker == robot_ ? robot_out_of_order_ : human_out_of_order_;
  c.executed.push_back(e);
}

void CellProductionStage::end_cycle(double now, bool completed) noexcept {
  CellCycle& c = current();
  c.end = now;
  c.completed = completed;
  const double T = now - cycle_start_;
  c.robot_idle = std::max(0.0, T - robot_busy_);
  c.human_idle = std::max(0.0, T - human_busy_);
  ++done_cycles_;
}

void CellProductionStage::finish_person_task(double now) noexcept {
  const double actual = now - human_start_;
  for (const Sample& s : task_samples_)
    if (s.elapsed >= 0.2 * actual && s.elapsed <= 0.8 * actual) {
      oe_sum_ += std::abs(s.predicted_end - now);
      nominal_sum_ += std::abs(s.nominal_end - now);
      ++samples_;
    }
  task_samples_.clear();
  record(human_, person_task_, human_start_, now);
  event(TaskEventKind::ended, person_task_, human_, now);
  human_busy_ += actual;
  person_task_ = -1;
}

void CellProductionStage::apply(const CellAnswer& a, double now) {
  if (a.sampled) {
    if (a.sample_ok) {
      if (task_samples_.size() < task_samples_.capacity())
        task_samples_.push_back({now - human_start_, a.predicted_end, human_start_ + human_nominal_});
    } else {
      ++dropouts_;
    }
  }
  if (a.replan) {
    if (a.replan_record.applied) {
      ++current().replans;
      event(TaskEventKind::replanned, -1, -1, now);
    }
    if (replans_.size() < replans_.capacity()) replans_.push_back(a.replan_record);
  }
  // A dispatch to a worker that is busy cannot be (in-process and lock-step it never comes; in
  // real time a scheduler that took the cell's state twice might send it): ignored, counted.
  if ((a.person_task >= 0 && person_task_ >= 0) || (a.robot_task >= 0 && robot_task_ >= 0)) {
    ++ignored_;
  }
  if (a.person_task >= 0 && person_task_ < 0) {
    if (a.person_out_of_plan) ++out_of_plan_;
    if (a.person_out_of_order) ++out_of_order_;
    person_task_ = a.person_task;
    human_start_ = now;
    human_nominal_ = m_.duration(a.person_task, human_);
    human_out_of_order_ = a.person_out_of_order;
    task_samples_.clear();
    next_sample_ = now;
    event(TaskEventKind::started, person_task_, human_, now);
    // The simulated person's side: its script grows (LivePerson is simulator code).
    person_.append_script(ca_.scripts[static_cast<std::size_t>(a.person_task)], "cell_assembly.scripts");
  }
  if (a.robot_task >= 0 && robot_task_ < 0) {
    if (a.robot_out_of_order) ++out_of_order_;
    robot_task_ = a.robot_task;
    robot_start_ = now;
    robot_nominal_ = m_.duration(a.robot_task, robot_);
    robot_progress_ = 0.0;
    robot_out_of_order_ = a.robot_out_of_order;
    event(TaskEventKind::started, robot_task_, robot_, now);
  }
  if (a.cycle_ended) {
    end_cycle(now, a.cycle_completed);
    if (!done()) begin_cycle(now);
  }
  next_index_ = a.next_index;
}

void CellProductionStage::fill_resync(CellReport& r) noexcept {
  // What happened this period is in the state itself: the flags would count it twice.
  r.person_left = r.person_finished = r.robot_finished = false;
  r.resync = true;
  r.cycle = done_cycles_;
  r.cycle_start = cycle_start_;
  r.person_gone = gone_;
  r.person_task = person_task_;
  r.person_start = human_start_;
  r.robot_task = robot_task_;
  r.robot_start = robot_start_;
  r.done_count = 0;
  for (const scheduling::ExecutedTask& e : current().executed)
    if (!e.failed && r.done_count < CellReport::kMaxDone) {
      r.done_task[static_cast<std::size_t>(r.done_count)] = e.task;
      r.done_worker[static_cast<std::size_t>(r.done_count++)] = e.worker;
    }
  ++resyncs_;
}

void CellProductionStage::update(runtime::Cycle& c) noexcept {
  const double now = c.time;
  CellReport& r = report_;
  r = CellReport{};
  r.index = c.index;
  r.time = now;
  r.run = method_index_;
  if (!started_) {
    started_ = true;
    production_start_ = now;
    begin_cycle(now);
    r.begin = true;
  }
  if (done() || link_failed_) {
    limit_ = 0.0;
    return;
  }
  // Real time: the answers to earlier reports.
  while (link_.poll(answer_)) apply(answer_, now);
  if (done()) {
    limit_ = 0.0;
    return;
  }
  // The person stops working: the task in hand is pending again, layer 1 re-plans.
  if (!gone_ && ca_.person_leaves_at >= 0.0 && now - production_start_ >= ca_.person_leaves_at) {
    gone_ = true;
    if (person_task_ >= 0) {
      record(human_, person_task_, human_start_, now);
      CellCycle& cy = current();
      if (!cy.executed.empty()) cy.executed.back().failed = true;  // given up, not done
      event(TaskEventKind::failed, person_task_, human_, now);
      human_busy_ += now - human_start_;
      person_task_ = -1;
    }
    person_.leave();
    r.person_left = true;
  }
  // What the workers did.
  if (person_task_ >= 0 && person_.idle()) {
    finish_person_task(now);
    r.person_finished = true;
  }
  if (robot_task_ >= 0) {
    robot_progress_ += source_.rate() * period_;  // the rate the path ran at last period
    if (robot_progress_ >= robot_nominal_ - 0.5 * period_) {
      record(robot_, robot_task_, robot_start_, now);
      event(TaskEventKind::ended, robot_task_, robot_, now);
      robot_busy_ += now - robot_start_;
      robot_task_ = -1;
      r.robot_finished = true;
    }
  }
  // OE-DTW on the fused hand the safety layer was given.
  if (person_task_ >= 0 && now >= next_sample_) {
    next_sample_ += ca_.sample_period;
    const TrackedPerson& seen = safety_.person();
    const estimation::FusedJoint& h = seen.fused.joints[hand_];
    if (seen.known && h.valid && h.position.allFinite()) {
      r.sample = true;
      r.hand = h.position;
    } else {
      ++dropouts_;
    }
  }
  r.person_idle = person_.idle();
  r.timeout = now - cycle_start_ > ca_.max_cycle_factor * makespan_;
  // The scheduler's step changes nothing in a period with nothing to report, the person's rest
  // unchanged, and not the period it named (CellScheduler::step sets next_index): only the other
  // periods are asked.
  const bool ask = r.begin || r.person_left || r.person_finished || r.robot_finished || r.sample ||
                   r.timeout || r.person_idle != reported_idle_ || c.index >= next_index_;
  // A scheduler that (re)started gets the cell's state with this report (real time).
  const bool resync = link_.resync_wanted(now);
  if (resync) fill_resync(r);
  if (ask || resync) {
    ++exchanges_;
    reported_idle_ = r.person_idle;
    if (link_.exchange(r, answer_)) {
      apply(answer_, now);
    } else if (link_.failed()) {
      link_failed_ = true;
      limit_ = 0.0;
      return;
    }
  }
  const double reaction = reaction_ ? std::min(1.0, *reaction_) : 1.0;
  limit_ = robot_task_ >= 0 ? reaction : 0.0;
}

}  // namespace tandem::app
