#pragma once
// Seeded random task models and an exact brute-force solver for tests.

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>

#include "tandem/scheduling/replan.hpp"
#include "tandem/scheduling/schedule.hpp"

namespace tandem::scheduling::testing {

/// n tasks, workers {human, robot, (human2), (robot3)}, random capabilities, durations in [1, 10]
/// s, factors in [0, 1], weights in [0, 3] s, a random DAG (edge probability `edge_p`) over a
/// shuffled index order.
inline TaskModel random_model(std::mt19937& rng, int n, int workers, double edge_p = 0.3) {
  std::uniform_real_distribution<double> dur(1.0, 10.0), fac(0.0, 1.0), wt(0.0, 3.0), coin(0, 1);
  TaskModel m;
  m.name = "random";
  m.workers.push_back({"human", WorkerKind::human});
  m.workers.push_back({"robot", WorkerKind::robot});
  for (int w = 2; w < workers; ++w) {
    // The 4th worker is a second robot. (string + literal trips a GCC 12 -Wrestrict false
    // positive, hence +=.)
    std::string name = w == 3 ? "robot" : "human";
    name += std::to_string(w);
    m.workers.push_back({name, w == 3 ? WorkerKind::robot : WorkerKind::human});
  }
  m.weights = {wt(rng), wt(rng), wt(rng), wt(rng)};
  std::vector<int> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  for (int i = 0; i < n; ++i) {
    Task t;
    t.name = "t";
    t.name += std::to_string(i);
    t.options.assign(static_cast<std::size_t>(workers), std::nullopt);
    bool any = false;
    for (int w = 0; w < workers; ++w)
      if (coin(rng) < 0.7) {
        t.options[static_cast<std::size_t>(w)] =
            TaskOption{dur(rng), {fac(rng), fac(rng), fac(rng), fac(rng)}};
        any = true;
      }
    if (!any) {
      const int w = static_cast<int>(rng() % static_cast<unsigned>(workers));
      t.options[static_cast<std::size_t>(w)] = TaskOption{dur(rng), {fac(rng), 0, 0, 0}};
    }
    m.tasks.push_back(t);
  }
  // Edge a -> b when perm position of a < b's: acyclic by construction.
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      if (perm[static_cast<std::size_t>(a)] < perm[static_cast<std::size_t>(b)] &&
          coin(rng) < edge_p)
        m.tasks[static_cast<std::size_t>(b)].predecessors.push_back(a);
  return m;
}

/// Seeded disruption of `plan`: at now = U(0.15, 0.45) x its makespan, the running tasks overrun
/// by U(0, 60) % of their duration, and with probability 0.5 one pending task planned on a
/// robot may no longer be done by it (it failed there) when someone else can do it.
inline PlanContext disrupt(std::mt19937& rng, const TaskModel& m, const Schedule& plan) {
  std::uniform_real_distribution<double> when(0.15, 0.45), over(0.0, 0.6), coin(0.0, 1.0);
  const double now = when(rng) * plan.makespan;
  std::vector<double> end = plan.end_of;
  for (int i = 0; i < m.task_count(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (plan.worker_of[k] >= 0 && plan.start_of[k] < now && plan.end_of[k] > now)
      end[k] += over(rng) * (plan.end_of[k] - plan.start_of[k]);
  }
  PlanContext ctx = context_at(m, plan, now, end);
  if (coin(rng) < 0.5) {
    const int nw = m.worker_count();
    for (int i = 0; i < m.task_count(); ++i) {
      const int w = plan.worker_of[static_cast<std::size_t>(i)];
      if (!ctx.is_pending(i) || w < 0 ||
          m.workers[static_cast<std::size_t>(w)].kind != WorkerKind::robot)
        continue;
      int others = 0;
      for (int v = 0; v < nw; ++v) others += v != w && m.can_do(i, v) ? 1 : 0;
      if (others == 0) continue;
      ctx.forbidden.assign(static_cast<std::size_t>(m.task_count() * nw), 0);
      ctx.forbidden[static_cast<std::size_t>(i * nw + w)] = 1;
      break;
    }
  }
  return ctx;
}

/// The re-plan of the shipped models (tests and BM_Replan), no randomness: at `frac` of the
/// plan's makespan the running human tasks take 50 % longer, and the earliest pending task
/// planned on a robot that someone else can do has failed there (forbidden on that robot).
inline PlanContext overrun_and_robot_failure(const TaskModel& m, const Schedule& plan,
                                             double frac) {
  const double now = frac * plan.makespan;
  const int n = m.task_count(), nw = m.worker_count();
  auto kind = [&](int w) { return m.workers[static_cast<std::size_t>(w)].kind; };
  std::vector<double> end = plan.end_of;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (plan.start_of[k] < now && plan.end_of[k] > now &&
        kind(plan.worker_of[k]) == WorkerKind::human)
      end[k] += 0.5 * (plan.end_of[k] - plan.start_of[k]);
  }
  PlanContext ctx = context_at(m, plan, now, end);
  ctx.forbidden.assign(static_cast<std::size_t>(n * nw), 0);
  int first = -1;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!ctx.is_pending(i) || kind(plan.worker_of[k]) != WorkerKind::robot) continue;
    bool other = false;
    for (int w = 0; w < nw; ++w) other = other || (w != plan.worker_of[k] && m.can_do(i, w));
    if (other && (first < 0 || plan.start_of[k] < plan.start_of[static_cast<std::size_t>(first)]))
      first = i;
  }
  if (first >= 0)
    ctx.forbidden[static_cast<std::size_t>(first * nw +
                                           plan.worker_of[static_cast<std::size_t>(first)])] = 1;
  return ctx;
}

/// Exact optimum of c + sum p_iw x_iw by enumeration: every allowed assignment, and for each
/// every precedence-feasible order of the pending tasks, scheduled serially (each task as early
/// as its worker, predecessors, release and ready times allow). Sorting any optimal schedule by
/// start time gives one such order whose serial schedule is no later, so the minimum is exact.
inline double brute_force_optimum(const TaskModel& m, const PlanContext& ctx = {}) {
  const int n = m.task_count(), nw = m.worker_count();
  std::vector<int> pend;
  for (int i = 0; i < n; ++i)
    if (ctx.is_pending(i)) pend.push_back(i);
  double base = ctx.now;
  for (int w = 0; w < nw; ++w) base = std::max(base, ctx.ready(w));
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> assign(static_cast<std::size_t>(n), -1);
  std::vector<double> end(static_cast<std::size_t>(n), 0.0);
  std::vector<char> placed(static_cast<std::size_t>(n), 0);
  std::vector<double> wend(static_cast<std::size_t>(nw), 0.0);
  double cost = 0.0;

  std::function<void(std::size_t, double)> order_dfs = [&](std::size_t k, double mk) {
    if (cost + mk >= best) return;  // cannot improve (makespan only grows)
    if (k == pend.size()) {
      best = cost + mk;
      return;
    }
    for (int i : pend) {
      if (placed[static_cast<std::size_t>(i)]) continue;
      bool ready = true;
      double st = ctx.release(i);
      for (int p : m.tasks[static_cast<std::size_t>(i)].predecessors)
        if (ctx.is_pending(p)) {
          ready = ready && placed[static_cast<std::size_t>(p)];
          if (ready) st = std::max(st, end[static_cast<std::size_t>(p)]);
        }
      if (!ready) continue;
      const int w = assign[static_cast<std::size_t>(i)];
      st = std::max(st, std::max(ctx.ready(w), wend[static_cast<std::size_t>(w)]));
      const double saved = wend[static_cast<std::size_t>(w)];
      placed[static_cast<std::size_t>(i)] = 1;
      end[static_cast<std::size_t>(i)] = st + m.duration(i, w);
      wend[static_cast<std::size_t>(w)] = end[static_cast<std::size_t>(i)];
      order_dfs(k + 1, std::max(mk, end[static_cast<std::size_t>(i)]));
      wend[static_cast<std::size_t>(w)] = saved;
      placed[static_cast<std::size_t>(i)] = 0;
    }
  };
  std::function<void(std::size_t)> assign_dfs = [&](std::size_t k) {
    if (k == pend.size()) {
      std::fill(wend.begin(), wend.end(), -std::numeric_limits<double>::infinity());
      order_dfs(0, base);
      return;
    }
    const int i = pend[k];
    for (int w = 0; w < nw; ++w) {
      if (!ctx.allowed(m, i, w)) continue;
      assign[static_cast<std::size_t>(i)] = w;
      cost += m.cost(i, w);
      assign_dfs(k + 1);
      cost -= m.cost(i, w);
    }
  };
  assign_dfs(0);
  return best;
}

}  // namespace tandem::scheduling::testing
