#include "tandem/scheduling/milp_scheduler.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/scheduling/milp_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <fmt/format.h>

#include <coin/CbcModel.hpp>
#include <coin/CbcSolver.hpp>
#include <coin/CoinPackedMatrix.hpp>
#include <coin/OsiClpSolverInterface.hpp>

namespace tandem::scheduling {

namespace {

std::size_t u(int i) { return static_cast<std::size_t>(i); }

/// Rows of the MILP as triplets, then one CoinPackedMatrix.
struct Builder {
  std::vector<int> rows, cols;
  std::vector<double> vals, row_lo, row_hi;
  int add_row(double lo, double hi) {
    row_lo.push_back(lo);
    row_hi.push_back(hi);
    return static_cast<int>(row_lo.size()) - 1;
  }
  void add(int r, int c, double v) {
    rows.push_back(r);
    cols.push_back(c);
    vals.push_back(v);
  }
};

}  // namespace

namespace detail {

void build_layer_one_milp(const TaskModel& m, const PlanContext& ctx, double upper,
                          LayerOneMilp& out) {
  const int n = m.task_count(), nw = m.worker_count();
  std::vector<int>& pend = out.pend;
  pend.clear();
  for (int i = 0; i < n; ++i)
    if (ctx.is_pending(i)) pend.push_back(i);

  // Horizon: any feasible schedule bounds c by its objective minus the least possible cost,
  // so every start and end lies in [0, H] and M = H suffices.
  double min_cost = 0.0, ready_max = ctx.now;
  for (int i : pend) {
    double c = kInf;
    for (int w = 0; w < nw; ++w)
      if (ctx.allowed(m, i, w)) c = std::min(c, m.cost(i, w));
    min_cost += c;
  }
  for (int w = 0; w < nw; ++w) ready_max = std::max(ready_max, ctx.ready(w));
  double horizon = upper - min_cost;
  if (!std::isfinite(upper)) {
    horizon = ready_max;
    for (int i : pend) {
      double d = 0.0;
      for (int w = 0; w < nw; ++w)
        if (ctx.allowed(m, i, w)) d = std::max(d, m.duration(i, w));
      horizon = std::max(horizon, ctx.release(i)) + d;
    }
  }
  horizon += 1e-6 * std::max(1.0, horizon);  // slack so the warm start is strictly inside
  out.horizon = horizon;

  // Heads (earliest starts) and tails (least time after an end) bound every start:
  // s_i in [head_i, H - tail_i - min_w t_iw], which gives each disjunction its own small M.
  const std::vector<double> tail = tail_lengths(m, ctx), head = head_lengths(m, ctx);
  std::vector<double> dmin(u(n), kInf);
  for (int i : pend)
    for (int w = 0; w < nw; ++w)
      if (ctx.allowed(m, i, w)) dmin[u(i)] = std::min(dmin[u(i)], m.duration(i, w));
  auto latest_end = [&](int i) { return horizon - tail[u(i)]; };

  // Columns: x_iw, s_i, c, y_ij.
  auto& xcol = out.xcol;
  auto& scol = out.scol;
  xcol.assign(u(n), std::vector<int>(u(nw), -1));
  scol.assign(u(n), -1);
  std::vector<double> col_lo, col_hi, obj;
  std::vector<char> is_int;
  auto add_col = [&](double lo, double hi, double c, bool integer) {
    col_lo.push_back(lo);
    col_hi.push_back(hi);
    obj.push_back(c);
    is_int.push_back(integer ? 1 : 0);
    return static_cast<int>(col_lo.size()) - 1;
  };
  for (int i : pend)
    for (int w = 0; w < nw; ++w)
      if (ctx.allowed(m, i, w)) xcol[u(i)][u(w)] = add_col(0.0, 1.0, m.cost(i, w), true);
  for (int i : pend)
    scol[u(i)] = add_col(head[u(i)], std::max(head[u(i)], latest_end(i) - dmin[u(i)]), 0.0, false);
  const int ccol = out.ccol = add_col(ready_max, horizon, 1.0, false);

  out.reach = m.transitive_predecessors();
  const auto& reach = out.reach;
  using Pair = LayerOneMilp::Pair;
  auto& pairs = out.pairs;
  pairs.clear();
  for (std::size_t a = 0; a < pend.size(); ++a)
    for (std::size_t b = a + 1; b < pend.size(); ++b) {
      const int i = pend[a], j = pend[b];
      if (reach[u(i)][u(j)] || reach[u(j)][u(i)]) continue;  // order fixed by precedence
      bool share = false;
      for (int w = 0; w < nw; ++w)
        share = share || (xcol[u(i)][u(w)] >= 0 && xcol[u(j)][u(w)] >= 0);
      if (share) pairs.push_back({i, j, add_col(0.0, 1.0, 0.0, true)});
    }

  Builder b;
  for (int i : pend) {  // each task on exactly one worker
    const int r = b.add_row(1.0, 1.0);
    for (int w = 0; w < nw; ++w)
      if (xcol[u(i)][u(w)] >= 0) b.add(r, xcol[u(i)][u(w)], 1.0);
  }
  for (int w = 0; w < nw; ++w) {  // eq. 7.1 load: sum t_iw x_iw - c <= -a_w
    const int r = b.add_row(-kInf, -ctx.ready(w));
    for (int i : pend)
      if (xcol[u(i)][u(w)] >= 0) b.add(r, xcol[u(i)][u(w)], m.duration(i, w));
    b.add(r, ccol, -1.0);
  }
  for (int i : pend) {
    for (int j : m.tasks[u(i)].predecessors) {  // s_i - s_j - d_j >= 0
      if (!ctx.is_pending(j)) continue;
      const int r = b.add_row(0.0, kInf);
      b.add(r, scol[u(i)], 1.0);
      b.add(r, scol[u(j)], -1.0);
      for (int w = 0; w < nw; ++w)
        if (xcol[u(j)][u(w)] >= 0) b.add(r, xcol[u(j)][u(w)], -m.duration(j, w));
    }
    const int r = b.add_row(tail[u(i)], kInf);  // c - s_i - d_i >= tail_i
    b.add(r, ccol, 1.0);
    b.add(r, scol[u(i)], -1.0);
    for (int w = 0; w < nw; ++w)
      if (xcol[u(i)][u(w)] >= 0) b.add(r, xcol[u(i)][u(w)], -m.duration(i, w));
    for (int w = 0; w < nw; ++w) {  // s_i - a_w x_iw >= 0
      if (xcol[u(i)][u(w)] < 0 || ctx.ready(w) <= ctx.release(i)) continue;
      const int rr = b.add_row(0.0, kInf);
      b.add(rr, scol[u(i)], 1.0);
      b.add(rr, xcol[u(i)][u(w)], -ctx.ready(w));
    }
  }
  // Precedence-load cuts (valid, much tighter than eq. 7.1's load row): the successors of k
  // that go to worker w all run on w after k ends, and its predecessors on w all run before
  // k starts:  c >= s_k + d_k + sum_{j in Succ*(k)} t_jw x_jw,
  //            s_k >= min release(Pred*(k)) + sum_{j in Pred*(k)} t_jw x_jw.
  for (int k : pend) {
    for (int w = 0; w < nw; ++w) {
      std::vector<int> succ, pred;
      double rel = kInf;
      for (int j : pend) {
        if (xcol[u(j)][u(w)] < 0) continue;
        if (reach[u(j)][u(k)]) succ.push_back(j);
        if (reach[u(k)][u(j)]) pred.push_back(j), rel = std::min(rel, ctx.release(j));
      }
      if (!succ.empty()) {
        const int r = b.add_row(0.0, kInf);
        b.add(r, ccol, 1.0);
        b.add(r, scol[u(k)], -1.0);
        for (int v = 0; v < nw; ++v)
          if (xcol[u(k)][u(v)] >= 0) b.add(r, xcol[u(k)][u(v)], -m.duration(k, v));
        for (int j : succ) b.add(r, xcol[u(j)][u(w)], -m.duration(j, w));
      }
      if (pred.size() >= 2) {  // one predecessor: the precedence row already says it
        const int r = b.add_row(rel, kInf);
        b.add(r, scol[u(k)], 1.0);
        for (int j : pred) b.add(r, xcol[u(j)][u(w)], -m.duration(j, w));
      }
    }
  }
  for (const Pair& pr : pairs) {
    for (int w = 0; w < nw; ++w) {
      const int xi = xcol[u(pr.i)][u(w)], xj = xcol[u(pr.j)][u(w)];
      if (xi < 0 || xj < 0) continue;
      // y = 1: i before j.  s_i + t_iw - s_j <= M1 (1 - y) + M1 (2 - x_iw - x_jw)
      // M bounds the left side whenever the row is relaxed (s_i <= latest_end - dmin).
      const double m1 =
          std::max(0.0, latest_end(pr.i) - dmin[u(pr.i)] + m.duration(pr.i, w) - head[u(pr.j)]);
      int r = b.add_row(-kInf, 3.0 * m1 - m.duration(pr.i, w));
      b.add(r, scol[u(pr.i)], 1.0);
      b.add(r, scol[u(pr.j)], -1.0);
      b.add(r, pr.col, m1);
      b.add(r, xi, m1);
      b.add(r, xj, m1);
      // y = 0: j before i.  s_j + t_jw - s_i <= M2 y + M2 (2 - x_iw - x_jw)
      const double m2 =
          std::max(0.0, latest_end(pr.j) - dmin[u(pr.j)] + m.duration(pr.j, w) - head[u(pr.i)]);
      r = b.add_row(-kInf, 2.0 * m2 - m.duration(pr.j, w));
      b.add(r, scol[u(pr.j)], 1.0);
      b.add(r, scol[u(pr.i)], -1.0);
      b.add(r, pr.col, -m2);
      b.add(r, xi, m2);
      b.add(r, xj, m2);
    }
  }

  const int ncols = static_cast<int>(col_lo.size());
  CoinPackedMatrix matrix(false, b.rows.data(), b.cols.data(), b.vals.data(),
                          static_cast<CoinBigIndex>(b.vals.size()));
  matrix.setDimensions(static_cast<int>(b.row_lo.size()), ncols);
  OsiClpSolverInterface& solver = out.solver;
  solver.messageHandler()->setLogLevel(0);
  solver.loadProblem(matrix, col_lo.data(), col_hi.data(), obj.data(), b.row_lo.data(),
                     b.row_hi.data());
  for (int c = 0; c < ncols; ++c)
    if (is_int[u(c)]) solver.setInteger(c);
  // Names: CBC's MIP start (CbcModel::setMIPStart) finds its columns by name.
  solver.setIntParam(OsiNameDiscipline, 1);
  for (int i : pend) {
    solver.setColName(scol[u(i)], fmt::format("s{}", i));
    for (int w = 0; w < nw; ++w)
      if (xcol[u(i)][u(w)] >= 0) solver.setColName(xcol[u(i)][u(w)], fmt::format("x{}_{}", i, w));
  }
  solver.setColName(ccol, "c");
  for (const Pair& pr : pairs) solver.setColName(pr.col, fmt::format("y{}_{}", pr.i, pr.j));
  out.stats.columns = ncols;
  out.stats.rows = static_cast<int>(b.row_lo.size());
  out.stats.binaries = static_cast<int>(std::count(is_int.begin(), is_int.end(), 1));
  out.stats.sequencing_pairs = static_cast<int>(pairs.size());
}

std::vector<std::pair<std::string, double>> integer_start(const LayerOneMilp& milp,
                                                          const Schedule& s) {
  std::vector<std::pair<std::string, double>> v;
  for (int i : milp.pend)
    for (std::size_t w = 0; w < milp.xcol[u(i)].size(); ++w)
      if (milp.xcol[u(i)][w] >= 0)
        v.emplace_back(milp.solver.getColName(milp.xcol[u(i)][w]),
                       s.worker_of[u(i)] == static_cast<int>(w) ? 1.0 : 0.0);
  // On different workers both values of y are feasible (the rows are relaxed by x).
  for (const auto& pr : milp.pairs)
    v.emplace_back(milp.solver.getColName(pr.col),
                   s.start_of[u(pr.i)] < s.start_of[u(pr.j)] ? 1.0 : 0.0);
  return v;
}

Schedule schedule_of_solution(const TaskModel& m, const PlanContext& ctx, const LayerOneMilp& milp,
                              const double* x) {
  std::vector<int> assign(u(m.task_count()), -1);
  for (int i : milp.pend)
    for (std::size_t w = 0; w < milp.xcol[u(i)].size(); ++w)
      if (milp.xcol[u(i)][w] >= 0 && x[milp.xcol[u(i)][w]] > 0.5)
        assign[u(i)] = static_cast<int>(w);
  std::vector<int> order = milp.pend;
  std::stable_sort(order.begin(), order.end(), [&](int a, int c) {
    const double sa = x[milp.scol[u(a)]], sc = x[milp.scol[u(c)]];
    if (std::abs(sa - sc) > 1e-7) return sa < sc;
    return milp.reach[u(c)][u(a)] != 0;  // equal starts: a predecessor first
  });
  return build_schedule(m, order, assign, ctx);
}

}  // namespace detail

Schedule solve_schedule(const TaskModel& m, const PlanContext& ctx, const MilpParams& p,
                        MilpStats* stats) {
  validate_params(p, "MilpParams");
  const int n = m.task_count(), nw = m.worker_count();
  std::vector<int> pend;
  for (int i = 0; i < n; ++i)
    if (ctx.is_pending(i)) pend.push_back(i);
  if (pend.empty()) {
    Schedule s = build_schedule(m, {}, std::vector<int>(u(n), -1), ctx);
    s.status = Status::ok;
    s.proven_optimal = true;
    s.best_bound = s.objective;
    return s;
  }
  for (int i : pend) {
    bool any = false;
    for (int w = 0; w < nw; ++w) any = any || ctx.allowed(m, i, w);
    if (!any) {
      Schedule s;
      s.status = Status::infeasible;
      return s;
    }
  }
  // Warm start (the better of two greedy list schedules) and horizon.
  Schedule warm = greedy_schedule(m, ctx, false);
  const Schedule warm2 = greedy_schedule(m, ctx, true);
  if (warm2.objective < warm.objective) warm = warm2;
  detail::LayerOneMilp milp;
  detail::build_layer_one_milp(m, ctx, p.warm_start ? warm.objective : kNaN, milp);
  if (stats) *stats = milp.stats;

  CbcModel model(milp.solver);
  model.setLogLevel(0);
  model.messageHandler()->setLogLevel(0);
  // The greedy schedule enters as a cutoff, not as an incumbent: CbcMain1 with a solution set
  // by setBestSolution() returned a non-optimal "proven optimal" result on a 6-task random
  // instance (CBC 2.10.8); a cutoff is only a bound and stays exact.
  const double cutoff = warm.objective + std::max(1e-6, p.absolute_gap);
  if (p.warm_start && warm.feasible()) model.setCutoff(cutoff);
  // CBC's standalone driver: preprocessing, its default cut generators and heuristics. It
  // closes this model's gap with far fewer nodes than a bare CbcModel::branchAndBound (28 vs
  // ~1200 nodes on the elevator panel). Single-threaded, so runs are reproducible.
  const std::string nodes = std::to_string(p.max_nodes), secs = fmt::format("{}", p.max_seconds),
                    gap = fmt::format("{}", p.absolute_gap);
  std::vector<const char*> args = {"tandem",     "-log",          "0",           "-slog",
                                   "0",          "-maxNodes",     nodes.c_str(), "-seconds",
                                   secs.c_str(), "-allowableGap", gap.c_str(),   "-ratioGap",
                                   "0"};
  if (!p.cuts) args.insert(args.end(), {"-cuts", "off"});
  args.insert(args.end(), {"-solve", "-quit"});
  CbcMain0(model);
  model.setLogLevel(0);
  CbcMain1(static_cast<int>(args.size()), args.data(), model);

  const double* x = model.bestSolution();
  Schedule out;
  if (x == nullptr && p.warm_start && warm.feasible() && model.isProvenInfeasible()) {
    // Nothing better than the cutoff exists: the warm start is optimal (within the gap).
    out = warm;
    out.proven_optimal = true;
    out.best_bound = warm.objective;
    out.nodes = model.getNodeCount();
    return out;
  }
  if (x == nullptr && warm.feasible() && !model.isProvenInfeasible()) {
    // A limit stopped CBC before it beat the greedy schedule: return that, unproven.
    out = warm;
    out.status = Status::not_converged;
    out.proven_optimal = false;
    out.best_bound = model.getBestPossibleObjValue();
    out.nodes = model.getNodeCount();
    return out;
  }
  if (x == nullptr) {
    out.status = model.isProvenInfeasible() ? Status::infeasible : Status::not_converged;
    out.nodes = model.getNodeCount();
    return out;
  }
  // Left shift: the MILP's assignment and order, each task as early as possible.
  out = detail::schedule_of_solution(m, ctx, milp, x);
  out.proven_optimal = model.isProvenOptimal();
  out.status = out.status == Status::ok ? (out.proven_optimal ? Status::ok : Status::not_converged)
                                        : out.status;
  out.best_bound = out.proven_optimal ? std::min(model.getBestPossibleObjValue(), out.objective)
                                      : model.getBestPossibleObjValue();
  out.nodes = model.getNodeCount();
  return out;
}

}  // namespace tandem::scheduling
