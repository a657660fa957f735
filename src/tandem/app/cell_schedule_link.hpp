#pragma once
/// The two halves of the assembly cell's production (docs/cell-assembly.md, docs/distribution.md)
/// and what passes between them: the cell (CellProductionStage: the person's and the robot's
/// tasks as they run, in the 1 kHz loop) reports what happened in a period, the scheduler
/// (CellScheduler: layer 2's Coordinator, OE-DTW and layer 1's re-plans) answers with dispatches.
/// The cell asks only in a period that needs an answer (something to report, a worker idle, or
/// the period the scheduler named, when a re-plan's answer is due); in every other period the
/// scheduler's step would change nothing. In-process the link calls the scheduler directly
/// (InProcessSchedulerLink); `tandem node control` + `tandem node scheduler` put DDS between
/// them (SchedulerNodeLink).

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "tandem/core/types.hpp"
#include "tandem/scheduling/line_simulation.hpp"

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

/// What the cell tells the scheduler in one period.
struct CellReport {
  std::int64_t index = 0;  ///< period since the production run's loop started
  double time = 0.0;       ///< s, cell time
  int run = 0;             ///< the method's place in the scenario's list
  bool begin = false;            ///< the production's first period: begin cycle 1
  bool person_left = false;      ///< the person stopped working (person_leaves_at)
  bool person_finished = false;  ///< the person's task ended (script done, at rest)
  bool robot_finished = false;   ///< the robot's path ran the task's nominal time
  bool sample = false;           ///< a fused hand sample for OE-DTW (sample_period)
  Vec3 hand = Vec3::Zero();      ///< m, base frame
  bool person_idle = false;      ///< the simulated person is at rest with nothing to do
  bool timeout = false;          ///< the cycle ran past max_cycle_factor × the plan
  /// Real time: the cell's state for a scheduler that (re)started (the fields below).
  bool resync = false;
  static constexpr int kMaxDone = 32;
  int cycle = 0;               ///< 0-based
  double cycle_start = 0.0;    ///< s
  bool person_gone = false;
  int person_task = -1, robot_task = -1;     ///< running, -1: none
  double person_start = 0.0, robot_start = 0.0;  ///< s
  int done_count = 0;          ///< tasks done in the cycle, in order
  std::array<std::int32_t, kMaxDone> done_task{}, done_worker{};
};

/// The scheduler's answer to a report.
struct CellAnswer {
  std::int64_t index = 0;  ///< the report's
  bool sampled = false;          ///< the report had a hand sample
  bool sample_ok = false;        ///< OE-DTW took the sample
  double predicted_end = 0.0;    ///< s: then the person's task's predicted end
  int person_task = -1;          ///< a task the person starts now, -1: none
  bool person_out_of_order = false, person_out_of_plan = false;
  int robot_task = -1;           ///< a task the robot starts now
  bool robot_out_of_order = false;
  bool replan = false;           ///< a layer-1 answer came back (applied or not)
  CellReplan replan_record;
  bool cycle_ended = false, cycle_completed = false;
  /// Ask again at this period at the latest, even with nothing to report (a re-plan due).
  std::int64_t next_index = std::numeric_limits<std::int64_t>::max();
};

class CellSchedulerLink {
 public:
  virtual ~CellSchedulerLink() = default;
  /// The loop's side: sends `r`; true when its answer is in `a` now (in-process, lock-step).
  /// False: none now (real time: it comes through poll(); or the link failed()).
  virtual bool exchange(const CellReport& r, CellAnswer& a) noexcept = 0;
  /// Real time: an answer that came since (each once, in order). Wait-free.
  virtual bool poll(CellAnswer& /*a*/) noexcept { return false; }
  /// The link is gone for good (lock-step: a period unanswered): the cell holds.
  virtual bool failed() const noexcept { return false; }
  /// Real time, each period with the cell time `now` (s): the scheduler (re)appeared, this
  /// period's report carries the cell's state (CellReport::resync).
  virtual bool resync_wanted(double /*now*/) noexcept { return false; }
};

}  // namespace tandem::app
