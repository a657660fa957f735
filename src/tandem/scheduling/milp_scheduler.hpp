#pragma once
/// Layer 1 of the two-layer scheduler (thesis sec. 7.3.2): optimal task assignment and timed
/// sequencing by a MILP, solved with CBC.
///
/// Eq. 7.1 (assignment x_iw, cycle time c, min sum p_iw x_iw + c, each task on one worker, each
/// worker's load <= c) extended with start times s_i and a disjunctive big-M sequencing so
/// that the optimum is a valid timed schedule (docs/scheduling.md, "Formulation"):
///
///   min  c + sum_iw p_iw x_iw
///   s.t. sum_w x_iw = 1                                        every task on one worker
///        sum_i t_iw x_iw <= c - a_w                            load (eq. 7.1), a_w worker ready
///        s_i >= s_j + sum_w t_jw x_jw          j in P_i        precedence with time
///        c >= s_i + sum_w t_iw x_iw + tail_i                   cycle time
///        s_i >= a_w x_iw,  s_i >= r_i                          ready and release times
///        s_i + t_iw <= s_j + M (1 - y_ij) + M (2 - x_iw - x_jw)  } i, j unordered by P,
///        s_j + t_jw <= s_i + M y_ij       + M (2 - x_iw - x_jw)  } both doable by w
///
/// M is the horizon from a greedy warm start (an upper bound on c), which keeps M small.

#include "tandem/scheduling/schedule.hpp"

namespace tandem::scheduling {

struct MilpParams {
  /// Node limit of branch and bound: bounds the work deterministically (unlike a time limit).
  int max_nodes = 1000000;
  /// Wall-time safety limit inside CBC, s (a guard only; node limits keep runs reproducible).
  double max_seconds = 60.0;
  /// Absolute optimality gap accepted as "proven optimal", s-equivalent.
  double absolute_gap = 1e-6;
  /// Start from the better of two greedy list schedules (also sets the big-M horizon).
  bool warm_start = true;
  /// CBC cut generators (its defaults: probing, Gomory, knapsack, MIR, flow cover, clique...).
  bool cuts = true;
  template <class V>
  void visit(V& v) {
    v("max_nodes", max_nodes, Range::closed(1, 1e9));
    v("max_seconds", max_seconds, Range::positive(), "s");
    v("absolute_gap", absolute_gap, Range::non_negative(), "s");
    v("warm_start", warm_start);
    v("cuts", cuts);
  }
};

/// Sizes of the MILP that was built.
struct MilpStats {
  int columns = 0;
  int rows = 0;
  int binaries = 0;
  int sequencing_pairs = 0;
};

/// Solves layer 1 for the pending tasks of `m` under `ctx` (the whole cycle by default).
/// Status ok with proven_optimal when CBC closed the gap; not_converged with the best schedule
/// found when a limit stopped it; infeasible when no schedule exists (e.g. every allowed
/// worker forbidden for a task). The returned schedule is "left-shifted": the MILP's assignment
/// and per-worker order, each task started as early as possible (never later than the MILP's).
Schedule solve_schedule(const TaskModel& m, const PlanContext& ctx = {}, const MilpParams& p = {},
                        MilpStats* stats = nullptr);

}  // namespace tandem::scheduling
