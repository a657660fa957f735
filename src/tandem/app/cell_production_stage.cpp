#include "tandem/app/cell_production_stage.hpp"

#include <algorithm>
#include <cmath>

#include "tandem/core/config.hpp"

namespace tandem::app {

using scheduling::WorkerKind;

CellProductionStage::CellProductionStage(
    const scheduling::TaskModel& m, const CellAssemblyScenario& ca, scheduling::Method method,
    const scheduling::Schedule& plan, std::vector<std::unique_ptr<scheduling::OeDtw>> predictors,
    sim::LivePerson& person, const SafetyStage& safety, model::SkeletonJoint hand,
    const PickPlaceSource& source, const double* reaction, runtime::WorkerLane& lane, double period,
    std::uint64_t seed)
    : m_(m),
      ca_(ca),
      method_(method),
      plan_(plan),
      coord_(m, std::move(predictors)),
      person_(person),
      safety_(safety),
      hand_(static_cast<std::size_t>(model::index(hand))),
      source_(source),
      reaction_(reaction),
      lane_(lane),
      period_(period),
      job_(m, ca.replan),
      rng_(seed) {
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
  coord_.begin_cycle(plan, method, 0.0);
  job_.ctx = coord_.replan_context(0.0);  // sizes the job's vectors once
  job_.incumbent = plan;
}

void CellProductionStage::begin_cycle(double now) noexcept {
  coord_.begin_cycle(plan_, method_, now);
  job_posted_ = false;  // an answer still on the lane belongs to the last cycle: dropped
  cycle_start_ = now;
  CellCycle& c = current();
  c.start = now;
  c.replans = 0;
  c.executed.clear();
  robot_busy_ = human_busy_ = 0.0;
  if (gone_) coord_.person_left(human_, now);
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
  const scheduling::RunningTask& r = coord_.running(human_);
  const double actual = now - r.start;
  for (const Sample& s : task_samples_)
    if (s.elapsed >= 0.2 * actual && s.elapsed <= 0.8 * actual) {
      oe_sum_ += std::abs(s.predicted_end - now);
      nominal_sum_ += std::abs(s.nominal_end - now);
      ++samples_;
    }
  task_samples_.clear();
  record(human_, r.task, r.start, now);
  human_busy_ += actual;
  coord_.task_finished(human_, now);
}

void CellProductionStage::start(int worker, const scheduling::Dispatch& d, double now, bool report) {
  if (report) coord_.task_started(worker, d.task, now);
  if (worker == human_) drawn_ = false;
  if (d.out_of_order) ++out_of_order_;
  if (worker == robot_) {
    robot_progress_ = 0.0;
    robot_out_of_order_ = d.out_of_order;
  } else {
    human_out_of_order_ = d.out_of_order;
    task_samples_.clear();
    next_sample_ = now;
    // The simulated person's side: its script grows (LivePerson is simulator code).
    person_.append_script(ca_.scripts[static_cast<std::size_t>(d.task)], "cell_assembly.scripts");
  }
}

void CellProductionStage::update(runtime::Cycle& c) noexcept {
  const double now = c.time;
  if (!started_) {
    started_ = true;
    production_start_ = now;
    begin_cycle(now);
  }
  if (done()) {
    limit_ = 0.0;
    return;
  }
  // The person stops working: the task in hand is pending again, layer 1 re-plans.
  if (!gone_ && ca_.person_leaves_at >= 0.0 && now - production_start_ >= ca_.person_leaves_at) {
    gone_ = true;
    const scheduling::RunningTask& r = coord_.running(human_);
    if (r.task >= 0) {
      record(human_, r.task, r.start, now);
      CellCycle& cy = current();
      if (!cy.executed.empty()) cy.executed.back().failed = true;  // given up, not done
      human_busy_ += now - r.start;
    }
    person_.leave();
    coord_.person_left(human_, now);
  }
  // What the workers did.
  if (coord_.running(human_).task >= 0 && person_.idle()) finish_person_task(now);
  if (coord_.running(robot_).task >= 0) {
    robot_progress_ += source_.rate() * period_;  // the rate the path ran at last period
    const scheduling::RunningTask& r = coord_.running(robot_);
    if (robot_progress_ >= r.nominal - 0.5 * period_) {
      record(robot_, r.task, r.start, now);
      robot_busy_ += now - r.start;
      coord_.task_finished(robot_, now);
    }
  }
  // OE-DTW on the fused hand the safety layer was given.
  if (coord_.running(human_).task >= 0 && now >= next_sample_) {
    next_sample_ += ca_.sample_period;
    const TrackedPerson& seen = safety_.person();
    const estimation::FusedJoint& h = seen.fused.joints[hand_];
    if (seen.known && h.valid && h.position.allFinite() &&
        coord_.hand_sample(human_, h.position, now) == Status::ok) {
      const scheduling::RunningTask& r = coord_.running(human_);
      if (task_samples_.size() < task_samples_.capacity())
        task_samples_.push_back({now - r.start, r.predicted_end, r.start + r.nominal});
    } else {
      ++dropouts_;
    }
  }
  // Layer 1 on the worker lane: an answer in, a request out.
  if (job_posted_ && job_.done()) {
    job_posted_ = false;
    CellReplan rp;
    rp.time = job_.requested;
    rp.seconds = job_.result.seconds;
    rp.gap = job_.result.relative_gap;
    rp.proven = job_.result.proven_optimal;
    rp.cycle = done_cycles_;
    rp.applied = !job_.failed() && coord_.apply_plan(job_.result.schedule);
    if (rp.applied) ++current().replans;
    if (replans_.size() < replans_.capacity()) replans_.push_back(rp);
    job_.reset();
  }
  if (!job_posted_ && !job_.busy() && coord_.replan_requested()) {
    if (job_.done()) job_.reset();  // a dropped answer of the last cycle
    job_.ctx = coord_.replan_context(now);  // same sizes: no allocation
    job_.requested = now;
    job_posted_ = lane_.post(job_);
  }
  // Dispatch the idle workers: the person first (who may take a robot task that just became
  // ready before the robot does).
  if (!gone_ && coord_.running(human_).task < 0 && person_.idle()) {
    const scheduling::Dispatch d = coord_.next_dispatch(human_, now);
    if (d.task >= 0) {
      start(human_, d, now);
    } else if (const int i = coord_.out_of_plan_candidate(human_); !drawn_ && i >= 0) {
      // Nothing of their own ready: once per idle spell the person may take a robot task.
      drawn_ = true;
      if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < ca_.out_of_plan_probability) {
        coord_.out_of_plan(human_, i, now);
        ++out_of_plan_;
        start(human_, {i, false}, now, false);
      }
    }
  }
  if (coord_.running(robot_).task < 0) {
    const scheduling::Dispatch d = coord_.next_dispatch(robot_, now);
    if (d.task >= 0) start(robot_, d, now);
  }
  // The cycle's end (or given up when far beyond the plan).
  const bool all_done = coord_.tasks_left() == 0;
  if (all_done || now - cycle_start_ > ca_.max_cycle_factor * plan_.makespan) {
    end_cycle(now, all_done);
    if (!done()) begin_cycle(now);
  }
  const double reaction = reaction_ ? std::min(1.0, *reaction_) : 1.0;
  limit_ = coord_.running(robot_).task >= 0 ? reaction : 0.0;
}

}  // namespace tandem::app
