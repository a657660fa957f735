#pragma once
/// Internal to the scheduling module: the layer-1 MILP (milp_scheduler.hpp) as loaded into
/// CBC's LP solver, shared by solve_schedule() and replan_schedule().

#include <vector>

#include <coin/OsiClpSolverInterface.hpp>

#include "tandem/scheduling/milp_scheduler.hpp"

namespace tandem::scheduling::detail {

struct LayerOneMilp {
  std::vector<int> pend;               ///< pending tasks
  std::vector<std::vector<int>> xcol;  ///< [task][worker] column of x_iw, -1 if none
  std::vector<int> scol;               ///< [task] column of s_i, -1 if not pending
  int ccol = -1;                       ///< column of c
  struct Pair {
    int i, j, col;  ///< y_ij = 1: i before j
  };
  std::vector<Pair> pairs;
  std::vector<std::vector<char>> reach;  ///< TaskModel::transitive_predecessors()
  double horizon = 0.0;                  ///< upper bound on c (and every end), s
  OsiClpSolverInterface solver;          ///< the loaded MILP, integers marked, columns named
  MilpStats stats;
};

/// Builds the MILP of the pending tasks of `m` under `ctx`. Requires at least one pending task
/// and every pending task allowed on some worker. `upper`: the objective of a feasible schedule
/// (its horizon is UB − Σ min p_iw, which keeps every big-M small); NaN: a horizon from the
/// sum of the longest durations, valid for any schedule without idle time.
void build_layer_one_milp(const TaskModel& m, const PlanContext& ctx, double upper,
                          LayerOneMilp& out);

/// The integer columns (x_iw, y_ij) of a schedule valid under the MILP's context: what a MIP
/// start needs (CBC solves the LP of the continuous columns with the integers fixed).
std::vector<std::pair<std::string, double>> integer_start(const LayerOneMilp& milp,
                                                          const Schedule& s);

/// The left-shifted schedule of a MILP solution `x`: its assignment and per-worker order,
/// each task as early as possible (never later than in `x`).
Schedule schedule_of_solution(const TaskModel& m, const PlanContext& ctx, const LayerOneMilp& milp,
                              const double* x);

}  // namespace tandem::scheduling::detail
