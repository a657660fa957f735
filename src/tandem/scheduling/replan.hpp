#pragma once
/// Budgeted layer-1 re-planning (issue 18): the plan in force, adjusted to what has happened,
/// is CBC's starting solution (MIP start), and the call returns within a wall-time budget with
/// the best plan found, its objective, the best bound, the relative gap and whether it is
/// proven optimal. It never returns a plan worse than the one it started from, nor one that
/// fails schedule_violations() (checked here, independently of CBC).
/// Settings and measured figures: docs/scheduling.md, "Budgeted re-planning".

#include <vector>

#include "tandem/scheduling/milp_scheduler.hpp"

namespace tandem::scheduling {

struct ReplanParams {
  /// Wall-time budget of the whole call (incumbent, MILP, CBC, checks), s.
  double budget = 0.1;
  // CBC's preprocessing is always off here: it gained nothing within the budget, and
  // CglPreProcess::postProcess segfaulted (CBC 2.10.8) when the time limit struck during it.
  /// CBC's cut generators. Off: the root cut loop took the whole 0.1 s budget without a
  /// branch (docs/scheduling.md, measured table).
  bool cuts = false;
  /// CBC's primal heuristics (feasibility pump, RINS, diving...). Off: more nodes per second,
  /// and the MIP start already gives the incumbent.
  bool heuristics = false;
  /// Improve the start by local search (move a task to another worker or place in the order)
  /// before CBC, for at most `local_search_share` of the budget.
  bool local_search = true;
  double local_search_share = 0.25;
  /// Node limit of branch and bound (the budget is usually the tighter limit).
  int max_nodes = 1000000;
  /// Absolute optimality gap accepted as "proven optimal", s-equivalent.
  double absolute_gap = 1e-6;
  /// Part of the budget kept for reading and checking CBC's answer, s. CBC checks its clock
  /// between nodes and cut passes only, so it may overrun its own limit by a little.
  double reserve = 0.005;
  /// Below this much time left for CBC it is not called: the start plan is returned with the
  /// combinatorial bound (CBC's own set-up takes ~1 ms).
  double min_solver_time = 0.002;
  template <class V>
  void visit(V& v) {
    v("budget", budget, Range::positive(), "s");
    v("cuts", cuts);
    v("heuristics", heuristics);
    v("local_search", local_search);
    v("local_search_share", local_search_share, Range::closed(0.0, 1.0));
    v("max_nodes", max_nodes, Range::closed(1, 1e9));
    v("absolute_gap", absolute_gap, Range::non_negative(), "s");
    v("reserve", reserve, Range::non_negative(), "s");
    v("min_solver_time", min_solver_time, Range::non_negative(), "s");
  }
};

struct ReplanResult {
  /// The best plan found: status ok when proven optimal, not_converged when the budget or the
  /// node limit stopped CBC, infeasible when no plan exists (a task nobody may do).
  Schedule schedule;
  double incumbent_objective = 0.0;  ///< the plan in force adjusted to the context
  double start_objective = 0.0;      ///< CBC's start: best of that and two greedy plans, improved
  double objective = 0.0;            ///< of `schedule`, <= start_objective <= incumbent_objective
  double best_bound = 0.0;           ///< proven lower bound on the optimum (CBC's or combinatorial)
  double relative_gap = 0.0;         ///< (objective − best_bound) / objective
  bool proven_optimal = false;
  bool solver_ran = false;  ///< false when the budget left no time for CBC
  bool improved = false;    ///< CBC found a plan better than the start
  long nodes = 0;           ///< branch-and-bound nodes
  double seconds = 0.0;     ///< wall time of the call, s
};

/// The plan in force adjusted to `ctx`: the pending tasks on the workers `plan` gave them (an
/// unplanned or now forbidden task goes to its allowed worker with the least duration + cost),
/// in the plan's order (start times, predecessors first), each as early as `ctx` allows.
/// Done and running tasks are not pending: `ctx` holds them as worker-ready and release times.
Schedule adjust_plan(const TaskModel& m, const Schedule& plan, const PlanContext& ctx);

/// A lower bound on the objective of any plan of `ctx`, without a solver: the least cost of
/// every task plus the longest of: every worker's ready time, every task's head + least
/// duration + tail, and the least total work spread over the workers from their ready times.
double plan_lower_bound(const TaskModel& m, const PlanContext& ctx);

/// What is left at `now` of a plan that has been followed: tasks that ended by `now` are done,
/// tasks that started keep their start and end at `actual_end[i]` (NaN or an empty vector:
/// the planned end), which delays their worker and their successors. Successors of done tasks
/// are released at `now`.
PlanContext context_at(const TaskModel& m, const Schedule& plan, double now,
                       const std::vector<double>& actual_end = {});

/// Budgeted re-plan of the pending tasks of `m` under `ctx`, starting from `plan_in_force`.
ReplanResult replan_schedule(const TaskModel& m, const PlanContext& ctx,
                             const Schedule& plan_in_force, const ReplanParams& p = {});

}  // namespace tandem::scheduling
