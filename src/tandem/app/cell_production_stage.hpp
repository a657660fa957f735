#pragma once
/// Layer 2 of the two-layer scheduler in the 1 kHz loop of the assembly cell (issue 18,
/// docs/cell-assembly.md): a scheduling::Coordinator driven by what the live person and the robot
/// do. Each period: the person's task ends when the person has done its script and rests at
/// home; the robot's task ends when its path has run the task's nominal time (it runs slower when
/// the safety layer or the reaction policy slow it); the fused hand goes to OE-DTW at
/// sample_period; an idle worker gets its next dispatch (the person is fed the task's script); a
/// re-plan request goes to layer 1 on the worker lane (scheduling::replan_schedule within its
/// budget) and its answer comes back through apply_plan(). The robot's path is held (rate 0)
/// while it has no task: rate_limit() = hold × the reaction policy's rate, the limit of the
/// PathRateGovernor (after this stage). Cycles follow each other until `cycles` are done.
///
/// The person's side (feeding the simulated person its script) allocates; the coordinator, the
/// books and the job hand-over do not (sized at construction).

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "tandem/app/cell_assembly_scenario.hpp"
#include "tandem/app/pick_place_source.hpp"
#include "tandem/app/safety_stage.hpp"
#include "tandem/runtime/stage.hpp"
#include "tandem/runtime/worker_lane.hpp"
#include "tandem/scheduling/coordinator.hpp"
#include "tandem/scheduling/line_simulation.hpp"
#include "tandem/scheduling/replan.hpp"
#include "tandem/sim/live_person.hpp"

namespace tandem::app {

/// One production cycle as it ran.
struct CellCycle {
  double start = 0.0, end = 0.0;   ///< s, cell time
  double robot_idle = 0.0;         ///< s, cycle time − robot busy time
  double human_idle = 0.0;         ///< s, cycle time − person busy time (a person gone: all idle)
  int replans = 0;                 ///< layer-1 answers applied in the cycle
  bool completed = false;          ///< every task done (not given up at max_cycle_factor)
  std::vector<scheduling::ExecutedTask> executed;  ///< start/end in s from the cycle's start
  double cycle_time() const noexcept { return end - start; }
};

/// One layer-1 re-plan on the worker lane.
struct CellReplan {
  double time = 0.0;     ///< s, cell time of the request
  double seconds = 0.0;  ///< wall time of replan_schedule
  double gap = 0.0;      ///< relative gap of its answer
  bool proven = false, applied = false;
  int cycle = 0;
};

class CellProductionStage : public runtime::Stage {
 public:
  /// `predictors[i]`: OE-DTW of task i's reference execution (nullptr: none). Not owned: m, ca,
  /// plan, person, safety, source, reaction (may be null), lane. Throws ConfigError when the
  /// model has not one person and one robot.
  CellProductionStage(const scheduling::TaskModel& m, const CellAssemblyScenario& ca,
                      scheduling::Method method, const scheduling::Schedule& plan,
                      std::vector<std::unique_ptr<scheduling::OeDtw>> predictors,
                      sim::LivePerson& person, const SafetyStage& safety, model::SkeletonJoint hand,
                      const PickPlaceSource& source, const double* reaction,
                      runtime::WorkerLane& lane, double period, std::uint64_t seed);
  const char* name() const noexcept override { return "cell_production"; }
  void update(runtime::Cycle& c) noexcept override;

  const double* rate_limit() const noexcept { return &limit_; }
  bool done() const noexcept { return done_cycles_ >= ca_.cycles; }
  /// The cycle running now (0-based; = cycles once done).
  int cycle_index() const noexcept { return done_cycles_; }
  double cycle_start() const noexcept { return cycle_start_; }
  int person_task() const noexcept { return coord_.running(human_).task; }
  int robot_task() const noexcept { return coord_.running(robot_).task; }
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
  /// Tasks dispatched by layer 2 ahead of the plan, and re-plan requests left unserved because
  /// the lane was busy with one (served next).
  int out_of_order() const noexcept { return out_of_order_; }
  /// Robot tasks the person took out of plan.
  int out_of_plan() const noexcept { return out_of_plan_; }

 private:
  struct ReplanJob : runtime::Job {
    ReplanJob(const scheduling::TaskModel& m, const scheduling::ReplanParams& p) : m_(m), p_(p) {}
    void run() override {
      result = scheduling::replan_schedule(m_, ctx, incumbent, p_);
      if (result.schedule.feasible()) incumbent = result.schedule;
    }
    const scheduling::TaskModel& m_;
    const scheduling::ReplanParams& p_;
    scheduling::PlanContext ctx;
    scheduling::Schedule incumbent;
    scheduling::ReplanResult result;
    double requested = 0.0;
  };
  void begin_cycle(double now) noexcept;
  void end_cycle(double now, bool completed) noexcept;
  void record(int worker, int task, double start, double end) noexcept;
  void finish_person_task(double now) noexcept;
  /// `report`: tell the coordinator (task_started; out_of_plan() has told it already).
  void start(int worker, const scheduling::Dispatch& d, double now, bool report = true);
  CellCycle& current() noexcept { return cycles_[static_cast<std::size_t>(done_cycles_)]; }

  const scheduling::TaskModel& m_;
  const CellAssemblyScenario& ca_;
  scheduling::Method method_;
  const scheduling::Schedule& plan_;
  scheduling::Coordinator coord_;
  sim::LivePerson& person_;
  const SafetyStage& safety_;
  std::size_t hand_;
  const PickPlaceSource& source_;
  const double* reaction_;
  runtime::WorkerLane& lane_;
  double period_;
  int human_ = 0, robot_ = 1;
  ReplanJob job_;
  std::vector<CellCycle> cycles_;  // every cycle, sized at construction
  int done_cycles_ = 0;
  std::vector<CellReplan> replans_;
  bool robot_out_of_order_ = false, human_out_of_order_ = false;
  bool started_ = false, gone_ = false, job_posted_ = false;
  double cycle_start_ = 0.0, production_start_ = 0.0, limit_ = 0.0;
  double robot_progress_ = 0.0, robot_busy_ = 0.0, human_busy_ = 0.0, next_sample_ = 0.0;
  double human_start_ = 0.0, robot_start_ = 0.0;
  struct Sample {
    double elapsed, predicted_end, nominal_end;
  };
  std::vector<Sample> task_samples_;  // the person's running task
  double oe_sum_ = 0.0, nominal_sum_ = 0.0;
  long samples_ = 0, dropouts_ = 0;
  int out_of_order_ = 0, out_of_plan_ = 0;
  std::mt19937_64 rng_;
  bool drawn_ = false;  // the out-of-plan draw of this idle spell was made
};

}  // namespace tandem::app
