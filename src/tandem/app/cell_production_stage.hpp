#pragma once
/// The cell's half of the assembly cell's production in the 1 kHz loop (issue 18,
/// docs/cell-assembly.md); the scheduling half is CellScheduler, behind a CellSchedulerLink
/// (in-process, or `tandem node scheduler` over DDS). Each period: the person's task ends when
/// the person has done its script and rests at home; the robot's task ends when its path has
/// run the task's nominal time (it runs slower when the safety layer or the reaction policy slow
/// it); the fused hand the safety layer was given goes to OE-DTW at sample_period; what happened
/// goes to the scheduler, whose dispatches start the next tasks (the person is fed the task's
/// script). The robot's path is held (rate 0) while it has no task: rate_limit() = hold × the
/// reaction policy's rate, the limit of the PathRateGovernor (after this stage). Cycles follow
/// each other until `cycles` are done. The task events (started, ended, given up, re-plan
/// applied) go to a CellEventPublisher when one is given (rt/tandem/events).
///
/// The person's side (feeding the simulated person its script) allocates; the books and the
/// link's report and answer do not (sized at construction).

#include <cstdint>
#include <vector>

#include "tandem/app/cell_assembly_scenario.hpp"
#include "tandem/app/cell_schedule_link.hpp"
#include "tandem/app/pick_place_source.hpp"
#include "tandem/app/safety_stage.hpp"
#include "tandem/runtime/dds_event_publisher.hpp"
#include "tandem/runtime/stage.hpp"
#include "tandem/scheduling/schedule.hpp"
#include "tandem/sim/live_person.hpp"

namespace tandem::app {

class CellProductionStage : public runtime::Stage {
 public:
  /// Not owned: m, ca, plan, link, person, safety, source, reaction (may be null), events (may
  /// be null). `method_index`: the method's place in the scenario's list (the events' method).
  /// Throws ConfigError when the model has not one person and one robot.
  CellProductionStage(const scheduling::TaskModel& m, const CellAssemblyScenario& ca,
                      const scheduling::Schedule& plan, CellSchedulerLink& link,
                      sim::LivePerson& person, const SafetyStage& safety, model::SkeletonJoint hand,
                      const PickPlaceSource& source, const double* reaction, double period,
                      int method_index = 0, runtime::CellEventPublisher* events = nullptr);
  const char* name() const noexcept override { return "cell_production"; }
  void update(runtime::Cycle& c) noexcept override;

  const double* rate_limit() const noexcept { return &limit_; }
  bool done() const noexcept { return done_cycles_ >= ca_.cycles; }
  /// The link gave no answer (the scheduler node is gone): the robot holds from then on.
  bool link_failed() const noexcept { return link_failed_; }
  /// The cycle running now (0-based; = cycles once done).
  int cycle_index() const noexcept { return done_cycles_; }
  double cycle_start() const noexcept { return cycle_start_; }
  int person_task() const noexcept { return person_task_; }
  int robot_task() const noexcept { return robot_task_; }
  /// True once the person stopped working (person_leaves_at).
  bool person_gone() const noexcept { return gone_; }
  /// The cycles ended so far (a copy: not for the loop).
  std::vector<CellCycle> cycles() const {
    return {cycles_.begin(), cycles_.begin() + done_cycles_};
  }
  const std::vector<CellReplan>& replans() const noexcept { return replans_; }
  /// Predicted end of the person's running tasks against the truth, sampled at 20-80 % of each
  /// task: |OE-DTW − actual| and |start + nominal − actual| (s), summed, and the sample count.
  double oe_dtw_error_sum() const noexcept { return oe_sum_; }
  double nominal_error_sum() const noexcept { return nominal_sum_; }
  long prediction_samples() const noexcept { return samples_; }
  long hand_dropouts() const noexcept { return dropouts_; }
  /// Tasks dispatched by layer 2 ahead of the plan.
  int out_of_order() const noexcept { return out_of_order_; }
  /// Robot tasks the person took out of plan.
  int out_of_plan() const noexcept { return out_of_plan_; }
  /// Periods in which the cell asked the scheduler.
  long exchanges() const noexcept { return exchanges_; }
  /// Reports that carried the cell's state to a (re)started scheduler (real time).
  long resyncs() const noexcept { return resyncs_; }
  /// Dispatches to a busy worker, ignored (real time only).
  long ignored_dispatches() const noexcept { return ignored_; }

 private:
  void begin_cycle(double now) noexcept;
  void end_cycle(double now, bool completed) noexcept;
  void record(int worker, int task, double start, double end) noexcept;
  void event(runtime::TaskEventKind kind, int task, int worker, double now) noexcept;
  void finish_person_task(double now) noexcept;
  void apply(const CellAnswer& a, double now);
  void fill_resync(CellReport& r) noexcept;
  CellCycle& current() noexcept { return cycles_[static_cast<std::size_t>(done_cycles_)]; }

  const scheduling::TaskModel& m_;
  const CellAssemblyScenario& ca_;
  double makespan_;
  CellSchedulerLink& link_;
  sim::LivePerson& person_;
  const SafetyStage& safety_;
  std::size_t hand_;
  const PickPlaceSource& source_;
  const double* reaction_;
  double period_;
  int method_index_;
  runtime::CellEventPublisher* events_;
  int human_ = 0, robot_ = 1;
  CellReport report_;
  CellAnswer answer_;
  std::int64_t next_index_ = 0;  // the scheduler asked to be asked at this period
  std::vector<CellCycle> cycles_;  // every cycle, sized at construction
  int done_cycles_ = 0;
  std::vector<CellReplan> replans_;
  int person_task_ = -1, robot_task_ = -1;
  bool robot_out_of_order_ = false, human_out_of_order_ = false;
  bool started_ = false, gone_ = false, link_failed_ = false, reported_idle_ = false;
  double cycle_start_ = 0.0, production_start_ = 0.0, limit_ = 0.0;
  double robot_progress_ = 0.0, robot_busy_ = 0.0, human_busy_ = 0.0, next_sample_ = 0.0;
  double human_start_ = 0.0, robot_start_ = 0.0, human_nominal_ = 0.0, robot_nominal_ = 0.0;
  struct Sample {
    double elapsed, predicted_end, nominal_end;
  };
  std::vector<Sample> task_samples_;  // the person's running task
  double oe_sum_ = 0.0, nominal_sum_ = 0.0;
  long samples_ = 0, dropouts_ = 0, exchanges_ = 0, resyncs_ = 0, ignored_ = 0;
  int out_of_order_ = 0, out_of_plan_ = 0;
};

}  // namespace tandem::app
