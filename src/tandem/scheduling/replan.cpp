#include "tandem/scheduling/replan.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/scheduling/milp_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include <coin/CbcModel.hpp>
#include <coin/CbcSolver.hpp>

namespace tandem::scheduling {

namespace {

std::size_t u(int i) { return static_cast<std::size_t>(i); }

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool valid(const TaskModel& m, const Schedule& s, const PlanContext& ctx) {
  return s.feasible() && schedule_violations(m, s, ctx).empty();
}

/// Pending tasks of `s` by start time, a predecessor first on equal starts.
std::vector<int> order_of(const TaskModel& m, const Schedule& s, const PlanContext& ctx,
                          const std::vector<std::vector<char>>& reach) {
  std::vector<int> order;
  for (int i = 0; i < m.task_count(); ++i)
    if (ctx.is_pending(i)) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (s.start_of[u(a)] != s.start_of[u(b)]) return s.start_of[u(a)] < s.start_of[u(b)];
    return reach[u(b)][u(a)] != 0;
  });
  return order;
}

/// First-improvement local search on (assignment, order) of a valid schedule: move one task
/// to another allowed worker, or to another place in the order that keeps its predecessors
/// before and its successors after it; each candidate is rebuilt left-shifted. Stops at a
/// local optimum or at `deadline`.
Schedule local_search(const TaskModel& m, const PlanContext& ctx, Schedule s,
                      Clock::time_point deadline) {
  const auto reach = m.transitive_predecessors();
  const int nw = m.worker_count();
  auto better = [&](const Schedule& c) {
    return c.status == Status::ok && c.objective < s.objective - 1e-9;
  };
  for (bool improved = true; improved && Clock::now() < deadline;) {
    improved = false;
    std::vector<int> order = order_of(m, s, ctx, reach);
    std::vector<int> assign = s.worker_of;
    const auto len = order.size();
    for (std::size_t a = 0; a < len && !improved && Clock::now() < deadline; ++a) {
      const int i = order[a];
      for (int w = 0; w < nw && !improved; ++w) {
        if (w == assign[u(i)] || !ctx.allowed(m, i, w)) continue;
        std::vector<int> as = assign;
        as[u(i)] = w;
        Schedule c = build_schedule(m, order, as, ctx);
        if (better(c)) s = std::move(c), improved = true;
      }
      for (std::size_t b = 0; b < len && !improved; ++b) {
        if (b == a) continue;
        // Moving i from a to b passes the tasks between them: none may be ordered with i.
        bool ok = true;
        for (std::size_t k = std::min(a, b); k <= std::max(a, b) && ok; ++k)
          ok = k == a || (!reach[u(i)][u(order[k])] && !reach[u(order[k])][u(i)]);
        if (!ok && b > a) break;  // a longer move passes the same task
        if (!ok) continue;
        std::vector<int> o = order;
        o.erase(o.begin() + static_cast<std::ptrdiff_t>(a));
        o.insert(o.begin() + static_cast<std::ptrdiff_t>(b), i);
        Schedule c = build_schedule(m, o, assign, ctx);
        if (better(c)) s = std::move(c), improved = true;
      }
    }
  }
  return s;
}

}  // namespace

Schedule adjust_plan(const TaskModel& m, const Schedule& plan, const PlanContext& ctx) {
  const int n = m.task_count(), nw = m.worker_count();
  const bool sized = plan.worker_of.size() == u(n) && plan.start_of.size() == u(n);
  std::vector<int> assign(u(n), -1);
  std::vector<double> key(u(n), kInf);
  for (int i = 0; i < n; ++i) {
    if (!ctx.is_pending(i)) continue;
    if (sized && plan.worker_of[u(i)] >= 0 && plan.worker_of[u(i)] < nw &&
        ctx.allowed(m, i, plan.worker_of[u(i)])) {
      assign[u(i)] = plan.worker_of[u(i)];
      if (std::isfinite(plan.start_of[u(i)])) key[u(i)] = plan.start_of[u(i)];
      continue;
    }
    double best = kInf;  // not in the plan, or its worker may no longer do it
    for (int w = 0; w < nw; ++w)
      if (ctx.allowed(m, i, w) && m.duration(i, w) + m.cost(i, w) < best)
        best = m.duration(i, w) + m.cost(i, w), assign[u(i)] = w;
    if (assign[u(i)] < 0) {  // nobody may do it
      Schedule s;
      s.status = Status::infeasible;
      return s;
    }
  }
  // Precedence-consistent order: repeatedly the ready pending task planned earliest.
  std::vector<char> placed(u(n), 0);
  std::vector<int> order;
  for (;;) {
    int next = -1;
    for (int i = 0; i < n; ++i) {
      if (!ctx.is_pending(i) || placed[u(i)]) continue;
      bool ready = true;
      for (int q : m.tasks[u(i)].predecessors)
        ready = ready && (!ctx.is_pending(q) || placed[u(q)]);
      if (ready && (next < 0 || key[u(i)] < key[u(next)])) next = i;
    }
    if (next < 0) break;
    placed[u(next)] = 1;
    order.push_back(next);
  }
  return build_schedule(m, order, assign, ctx);
}

double plan_lower_bound(const TaskModel& m, const PlanContext& ctx) {
  const int n = m.task_count(), nw = m.worker_count();
  const std::vector<double> tail = tail_lengths(m, ctx), head = head_lengths(m, ctx);
  std::vector<double> dmin(u(n), kInf);
  double cost = 0.0, work = 0.0, mk = ctx.now, ready_sum = 0.0;
  for (int w = 0; w < nw; ++w) mk = std::max(mk, ctx.ready(w)), ready_sum += ctx.ready(w);
  for (int i = 0; i < n; ++i) {
    if (!ctx.is_pending(i)) continue;
    double c = kInf;
    for (int w = 0; w < nw; ++w)
      if (ctx.allowed(m, i, w))
        dmin[u(i)] = std::min(dmin[u(i)], m.duration(i, w)), c = std::min(c, m.cost(i, w));
    cost += c;
    work += dmin[u(i)];
  }
  for (int i = 0; i < n; ++i)
    if (ctx.is_pending(i)) mk = std::max(mk, head[u(i)] + dmin[u(i)] + tail[u(i)]);
  // Every worker w is busy at most c − ready_w, and the work is at least Σ min durations.
  mk = std::max(mk, (work + ready_sum) / nw);
  return mk + cost;
}

PlanContext context_at(const TaskModel& m, const Schedule& plan, double now,
                       const std::vector<double>& actual_end) {
  const int n = m.task_count(), nw = m.worker_count();
  PlanContext ctx;
  ctx.now = now;
  ctx.pending.assign(u(n), 1);
  ctx.task_release.assign(u(n), now);
  ctx.worker_ready.assign(u(nw), now);
  const auto reach = m.transitive_predecessors();
  for (int i = 0; i < n; ++i) {
    const int w = plan.worker_of[u(i)];
    if (w < 0 || !(plan.start_of[u(i)] < now)) continue;  // not started (or not planned)
    ctx.pending[u(i)] = 0;
    double end = plan.end_of[u(i)];
    if (!actual_end.empty() && std::isfinite(actual_end[u(i)])) end = actual_end[u(i)];
    if (end <= now) continue;  // done
    ctx.worker_ready[u(w)] = std::max(ctx.worker_ready[u(w)], end);
    for (int j = 0; j < n; ++j)
      if (reach[u(j)][u(i)]) ctx.task_release[u(j)] = std::max(ctx.task_release[u(j)], end);
  }
  return ctx;
}

ReplanResult replan_schedule(const TaskModel& m, const PlanContext& ctx,
                             const Schedule& plan_in_force, const ReplanParams& p) {
  const Clock::time_point t0 = Clock::now();
  validate_params(p, "ReplanParams");
  ReplanResult r;
  auto finish = [&](Schedule s, double bound) {
    r.objective = s.objective;
    r.best_bound = std::min(bound, s.objective);
    r.relative_gap = (s.objective - r.best_bound) / std::max(1e-9, std::abs(s.objective));
    r.proven_optimal = r.proven_optimal || s.objective - r.best_bound <= p.absolute_gap;
    s.proven_optimal = r.proven_optimal;
    s.best_bound = r.best_bound;
    s.nodes = r.nodes;
    s.status = r.proven_optimal ? Status::ok : Status::not_converged;
    r.schedule = std::move(s);
    r.seconds = seconds_since(t0);
    return r;
  };

  // The incumbent, and the start: the better of it and the two greedy list schedules (it
  // need not be the plan in force when that one has gone stale).
  const Schedule incumbent = adjust_plan(m, plan_in_force, ctx);
  Schedule start = valid(m, incumbent, ctx) ? incumbent : Schedule{};
  for (bool cost_aware : {false, true}) {
    Schedule g = greedy_schedule(m, ctx, cost_aware);
    if (valid(m, g, ctx) && (!start.feasible() || g.objective < start.objective))
      start = std::move(g);
  }
  if (!start.feasible()) {  // a pending task nobody may do
    r.schedule.status = Status::infeasible;
    r.seconds = seconds_since(t0);
    return r;
  }
  r.incumbent_objective = incumbent.feasible() ? incumbent.objective : start.objective;
  if (p.local_search) {
    const auto until = t0 + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(p.local_search_share * p.budget));
    Schedule ls = local_search(m, ctx, start, until);
    if (valid(m, ls, ctx) && ls.objective < start.objective) start = std::move(ls);
  }
  r.start_objective = start.objective;
  const double bound0 = plan_lower_bound(m, ctx);
  bool any_pending = false;
  for (int i = 0; i < m.task_count(); ++i) any_pending = any_pending || ctx.is_pending(i);
  if (!any_pending || start.objective - bound0 <= p.absolute_gap) return finish(start, bound0);

  const auto left = [&] { return p.budget - p.reserve - seconds_since(t0); };
  if (left() < p.min_solver_time) return finish(start, bound0);
  detail::LayerOneMilp milp;
  detail::build_layer_one_milp(m, ctx, start.objective, milp);
  if (left() < p.min_solver_time) return finish(start, bound0);

  CbcModel model(milp.solver);
  model.setLogLevel(0);
  model.messageHandler()->setLogLevel(0);
  // The start as CBC's incumbent: by column name, integers only (CBC solves for s and c).
  // (CbcMain1 handles a MIP start itself; a solution set with setBestSolution before it gave a
  // wrong "proven optimal" once, see solve_schedule.)
  model.setMIPStart(detail::integer_start(milp, start));
  const std::string nodes = std::to_string(p.max_nodes),
                    secs = fmt::format("{:.6f}", std::max(1e-4, left())),
                    gap = fmt::format("{}", p.absolute_gap);
  std::vector<const char*> args = {
      "tandem",  "-log",          "0",           "-slog",       "0",          "-timeMode",
      "elapsed", "-maxNodes",     nodes.c_str(), "-seconds",    secs.c_str(), "-ratioGap",
      "0",       "-allowableGap", gap.c_str(),   "-preprocess", "off"};
  if (!p.cuts) args.insert(args.end(), {"-cuts", "off"});
  if (!p.heuristics) args.insert(args.end(), {"-heuristics", "off"});
  args.insert(args.end(), {"-solve", "-quit"});
  CbcMain0(model);
  model.setLogLevel(0);
  CbcMain1(static_cast<int>(args.size()), args.data(), model);
  r.solver_ran = true;
  r.nodes = model.getNodeCount();

  double bound = bound0;
  const double cbc_bound = model.getBestPossibleObjValue();
  if (std::isfinite(cbc_bound) && std::abs(cbc_bound) < 1e30) bound = std::max(bound, cbc_bound);
  Schedule best = start;
  if (const double* x = model.bestSolution()) {
    Schedule s = detail::schedule_of_solution(m, ctx, milp, x);
    // Taken only if it is valid by our own check and really better.
    if (valid(m, s, ctx) && s.objective < start.objective - 1e-9) {
      best = std::move(s);
      r.improved = true;
    }
  }
  r.proven_optimal = model.isProvenOptimal() && best.objective <= model.getObjValue() + 1e-6;
  return finish(std::move(best), bound);
}

}  // namespace tandem::scheduling
