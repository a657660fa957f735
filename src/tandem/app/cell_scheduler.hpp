#pragma once
/// The scheduling half of the assembly cell's production (issue 18 layer 2, issue 20's scheduler
/// node): a scheduling::Coordinator with OE-DTW per task, driven by the cell's reports
/// (CellReport), answering with dispatches (CellAnswer); re-plan requests go to layer 1 on the
/// worker lane (scheduling::replan_schedule within its budget) and its answer back to the
/// coordinator. An idle person with nothing of their own ready takes a ready robot task once per
/// idle spell with out_of_plan_probability (the seeded draw is the scheduler's: the simulated
/// person's choice). Runs in the loop in-process (InProcessSchedulerLink) or in `tandem node
/// scheduler`. step() allocates nothing (sized at construction); layer 1 does, on the lane.

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "tandem/app/cell_assembly_scenario.hpp"
#include "tandem/app/cell_schedule_link.hpp"
#include "tandem/runtime/dds_event_publisher.hpp"
#include "tandem/runtime/worker_lane.hpp"
#include "tandem/scheduling/coordinator.hpp"
#include "tandem/scheduling/replan.hpp"

namespace tandem::app {

class CellScheduler {
 public:
  /// `predictors[i]`: OE-DTW of task i's reference execution (nullptr: none). Not owned: m, ca,
  /// plan, lane, schedules (may be null: the schedule in force is not published). `method_index`:
  /// the method's place in the scenario's list (the schedules' method). `poll_every`: periods
  /// between the asks while an idle worker's dispatch depends on the time (1: every period, the
  /// in-process run; the real-time node asks less often). ConfigError when the model has not one
  /// person and one robot.
  CellScheduler(const scheduling::TaskModel& m, const CellAssemblyScenario& ca,
                scheduling::Method method, int method_index, const scheduling::Schedule& plan,
                std::vector<std::unique_ptr<scheduling::OeDtw>> predictors,
                runtime::WorkerLane& lane, std::uint64_t seed,
                runtime::CellEventPublisher* schedules = nullptr, int poll_every = 1);
  /// One period's report in, its answer out.
  void step(const CellReport& r, CellAnswer& a) noexcept;
  int cycles_done() const noexcept { return done_cycles_; }
  bool done() const noexcept { return done_cycles_ >= ca_.cycles; }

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
  void resync(const CellReport& r) noexcept;
  void publish(const scheduling::Schedule& s, double offset, double now) noexcept;

  const scheduling::TaskModel& m_;
  const CellAssemblyScenario& ca_;
  scheduling::Method method_;
  int method_index_;
  const scheduling::Schedule& plan_;
  scheduling::Coordinator coord_;
  runtime::WorkerLane& lane_;
  runtime::CellEventPublisher* schedules_;
  int human_ = 0, robot_ = 1;
  ReplanJob job_;
  std::int64_t job_ready_ = 0;  // the period the lane's job is due (simulated lane)
  int done_cycles_ = 0;
  int poll_every_ = 1;
  bool gone_ = false, job_posted_ = false;
  bool drawn_ = false;  // the out-of-plan draw of this idle spell was made
  bool replan_now_ = false;  // after a resync: layer 1 plans the rest of the cycle
  std::uint32_t revision_ = 0;
  runtime::ScheduleRecord record_;
  std::mt19937_64 rng_;
};

/// The in-process link: the scheduler's step in the cell's period.
class InProcessSchedulerLink : public CellSchedulerLink {
 public:
  explicit InProcessSchedulerLink(CellScheduler& s) : s_(s) {}
  bool exchange(const CellReport& r, CellAnswer& a) noexcept override {
    s_.step(r, a);
    return true;
  }

 private:
  CellScheduler& s_;
};

}  // namespace tandem::app
