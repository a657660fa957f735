#pragma once
/// A timed schedule of a task model, the planning context for re-planning, a validity check,
/// and the list-scheduling heuristics shared by the MILP (warm start) and the baselines.

#include <algorithm>
#include <string>
#include <vector>

#include "tandem/core/status.hpp"
#include "tandem/scheduling/task_model.hpp"

namespace tandem::scheduling {

/// One task placed on one worker, times in s from the start of the cycle.
struct ScheduledTask {
  int task = -1;
  int worker = -1;
  double start = 0.0;
  double end = 0.0;
};

/// Result of a planner (layer 1 or a heuristic).
struct Schedule {
  Status status = Status::infeasible;  ///< ok (feasible), not_converged (limit hit), infeasible
  std::vector<std::vector<ScheduledTask>> by_worker;  ///< per worker, ordered by start
  std::vector<int> worker_of;    ///< per task: worker index, -1 when not planned (done)
  std::vector<double> start_of;  ///< per task, s (NaN when not planned)
  std::vector<double> end_of;    ///< per task, s (NaN when not planned)
  double makespan = 0.0;   ///< cycle time c: end of the last planned task (or worker ready), s
  double cost = 0.0;       ///< sum of p_iw over the planned assignment, s-equivalent
  double objective = 0.0;  ///< makespan + cost (eq. 7.1 objective)
  bool proven_optimal = false;
  double best_bound = 0.0;  ///< lower bound on the objective proven by the solver
  long nodes = 0;           ///< branch-and-bound nodes (0 for heuristics)
  bool feasible() const noexcept { return status == Status::ok || status == Status::not_converged; }
};

/// What is left to plan when re-planning in the middle of a cycle. Empty vectors mean
/// "plan everything from t = 0".
struct PlanContext {
  std::vector<char> pending;         ///< per task: 1 = plan it; 0 = done or running
  std::vector<double> task_release;  ///< per task: earliest start, s (ends of running preds)
  std::vector<double> worker_ready;  ///< per worker: when it is free, s
  std::vector<char> forbidden;       ///< [task * workers + worker]: 1 = may not assign
  double now = 0.0;                  ///< nothing starts before this, s

  bool is_pending(int i) const noexcept {
    return pending.empty() || pending[static_cast<std::size_t>(i)] != 0;
  }
  double release(int i) const noexcept {
    return task_release.empty() ? now : std::max(now, task_release[static_cast<std::size_t>(i)]);
  }
  double ready(int w) const noexcept {
    return worker_ready.empty() ? now : std::max(now, worker_ready[static_cast<std::size_t>(w)]);
  }
  bool allowed(const TaskModel& m, int i, int w) const noexcept {
    return m.can_do(i, w) &&
           (forbidden.empty() || !forbidden[static_cast<std::size_t>(i * m.worker_count() + w)]);
  }
};

/// Empty when `s` is a valid schedule of the pending tasks of `m` under `ctx`: every pending
/// task on exactly one allowed worker with end - start = its duration, precedences among pending
/// tasks respected, release and worker-ready times respected, no two tasks of one worker
/// overlapping, makespan and cost consistent. Otherwise the first violation, in words.
/// `tol` in s.
std::string schedule_violations(const TaskModel& m, const Schedule& s, const PlanContext& ctx = {},
                                double tol = 1e-6);

/// Serial schedule generation: tasks taken in `order` (a precedence-consistent order of the
/// pending tasks), each on worker `assign[i]`, started as early as its worker, its
/// predecessors, its release and its worker's ready time allow. Fills times, makespan, cost.
Schedule build_schedule(const TaskModel& m, const std::vector<int>& order,
                        const std::vector<int>& assign, const PlanContext& ctx = {});

/// Longest chain of minimum durations after each task (excluding it), s: a lower bound on the
/// time from a task's end to the end of the cycle.
std::vector<double> tail_lengths(const TaskModel& m, const PlanContext& ctx = {});

/// Earliest start of each pending task, s: its release, the earliest ready time of a worker
/// allowed to do it, and the longest chain of minimum durations of its pending predecessors
/// (0 for tasks not pending). A lower bound on its start in every feasible plan.
std::vector<double> head_lengths(const TaskModel& m, const PlanContext& ctx = {});

/// List scheduling (no optimisation): repeatedly take the ready task with the longest tail and
/// put it on the allowed worker that finishes it earliest; with `cost_aware`, on the worker
/// minimising finish time + p_iw. Status ok; proven_optimal false.
Schedule greedy_schedule(const TaskModel& m, const PlanContext& ctx = {}, bool cost_aware = false);

}  // namespace tandem::scheduling
