#include "tandem/scheduling/schedule.hpp"
#include "tandem/core/numbers.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace tandem::scheduling {

namespace {

std::size_t u(int i) { return static_cast<std::size_t>(i); }

double min_duration(const TaskModel& m, const PlanContext& ctx, int i) {
  double d = kInf;
  for (int w = 0; w < m.worker_count(); ++w)
    if (ctx.allowed(m, i, w)) d = std::min(d, m.duration(i, w));
  return d;
}

/// Earliest start of task i on worker w given what is already placed.
double earliest_start(const TaskModel& m, const PlanContext& ctx, const Schedule& s,
                      const std::vector<double>& worker_end, int i, int w) {
  double t = std::max(ctx.release(i), std::max(ctx.ready(w), worker_end[u(w)]));
  for (int p : m.tasks[u(i)].predecessors)
    if (ctx.is_pending(p)) t = std::max(t, s.end_of[u(p)]);
  return t;
}

Schedule empty_schedule(const TaskModel& m) {
  Schedule s;
  s.by_worker.assign(u(m.worker_count()), {});
  s.worker_of.assign(u(m.task_count()), -1);
  s.start_of.assign(u(m.task_count()), kNaN);
  s.end_of.assign(u(m.task_count()), kNaN);
  return s;
}

void finish(const TaskModel& m, const PlanContext& ctx, Schedule& s) {
  double mk = ctx.now;
  for (int w = 0; w < m.worker_count(); ++w) mk = std::max(mk, ctx.ready(w));
  s.cost = 0.0;
  for (int i = 0; i < m.task_count(); ++i) {
    if (s.worker_of[u(i)] < 0) continue;
    mk = std::max(mk, s.end_of[u(i)]);
    s.cost += m.cost(i, s.worker_of[u(i)]);
  }
  s.makespan = mk;
  s.objective = s.makespan + s.cost;
  for (auto& list : s.by_worker)
    std::stable_sort(list.begin(), list.end(), [](const ScheduledTask& a, const ScheduledTask& b) {
      return a.start < b.start;
    });
}

void place(Schedule& s, std::vector<double>& worker_end, int i, int w, double start, double d) {
  s.worker_of[u(i)] = w;
  s.start_of[u(i)] = start;
  s.end_of[u(i)] = start + d;
  worker_end[u(w)] = start + d;
  s.by_worker[u(w)].push_back({i, w, start, start + d});
}
}  // namespace

std::vector<double> tail_lengths(const TaskModel& m, const PlanContext& ctx) {
  const int n = m.task_count();
  std::vector<std::vector<int>> succ(u(n));
  for (int i = 0; i < n; ++i)
    if (ctx.is_pending(i))
      for (int p : m.tasks[u(i)].predecessors)
        if (ctx.is_pending(p)) succ[u(p)].push_back(i);
  std::vector<double> tail(u(n), -1.0);
  auto rec = [&](auto&& self, int j) -> double {
    if (tail[u(j)] >= 0.0) return tail[u(j)];
    double t = 0.0;
    for (int i : succ[u(j)]) t = std::max(t, min_duration(m, ctx, i) + self(self, i));
    return tail[u(j)] = t;
  };
  for (int j = 0; j < n; ++j)
    if (ctx.is_pending(j)) rec(rec, j);
  for (auto& t : tail) t = std::max(t, 0.0);
  return tail;
}

std::vector<double> head_lengths(const TaskModel& m, const PlanContext& ctx) {
  const int n = m.task_count(), nw = m.worker_count();
  std::vector<double> head(u(n), -1.0);
  auto rec = [&](auto&& self, int i) -> double {
    if (head[u(i)] >= 0.0) return head[u(i)];
    double ready_min = kInf;
    for (int w = 0; w < nw; ++w)
      if (ctx.allowed(m, i, w)) ready_min = std::min(ready_min, ctx.ready(w));
    double h = std::max(ctx.release(i), ready_min);
    for (int j : m.tasks[u(i)].predecessors)
      if (ctx.is_pending(j)) h = std::max(h, self(self, j) + min_duration(m, ctx, j));
    return head[u(i)] = h;
  };
  for (int i = 0; i < n; ++i)
    if (ctx.is_pending(i)) rec(rec, i);
  for (auto& h : head) h = std::max(h, 0.0);
  return head;
}

Schedule build_schedule(const TaskModel& m, const std::vector<int>& order,
                        const std::vector<int>& assign, const PlanContext& ctx) {
  Schedule s = empty_schedule(m);
  std::vector<double> worker_end(u(m.worker_count()), -kInf);
  s.status = Status::ok;
  for (int i : order) {
    const int w = assign[u(i)];
    if (w < 0 || !ctx.allowed(m, i, w)) {
      s.status = Status::invalid_input;
      continue;
    }
    for (int p : m.tasks[u(i)].predecessors)
      if (ctx.is_pending(p) && s.worker_of[u(p)] < 0) s.status = Status::invalid_input;
    place(s, worker_end, i, w, earliest_start(m, ctx, s, worker_end, i, w), m.duration(i, w));
  }
  finish(m, ctx, s);
  return s;
}

Schedule greedy_schedule(const TaskModel& m, const PlanContext& ctx, bool cost_aware) {
  const int n = m.task_count();
  const std::vector<double> tail = tail_lengths(m, ctx);
  Schedule s = empty_schedule(m);
  std::vector<double> worker_end(u(m.worker_count()), -kInf);
  int left = 0;
  for (int i = 0; i < n; ++i) left += ctx.is_pending(i) ? 1 : 0;
  s.status = Status::ok;
  while (left > 0) {
    int best = -1;
    double best_prio = -kInf;
    for (int i = 0; i < n; ++i) {
      if (!ctx.is_pending(i) || s.worker_of[u(i)] >= 0) continue;
      bool ready = true;
      for (int p : m.tasks[u(i)].predecessors)
        ready = ready && (!ctx.is_pending(p) || s.worker_of[u(p)] >= 0);
      if (!ready) continue;
      const double prio = tail[u(i)] + min_duration(m, ctx, i);
      if (prio > best_prio) best_prio = prio, best = i;
    }
    if (best < 0 || !std::isfinite(best_prio)) {  // a cycle or a task nobody may do
      s.status = Status::infeasible;
      break;
    }
    int bw = -1;
    double bscore = kInf, bstart = 0.0;
    for (int w = 0; w < m.worker_count(); ++w) {
      if (!ctx.allowed(m, best, w)) continue;
      const double st = earliest_start(m, ctx, s, worker_end, best, w);
      const double score = st + m.duration(best, w) + (cost_aware ? m.cost(best, w) : 0.0);
      if (score < bscore) bscore = score, bw = w, bstart = st;
    }
    place(s, worker_end, best, bw, bstart, m.duration(best, bw));
    --left;
  }
  finish(m, ctx, s);
  return s;
}

std::string schedule_violations(const TaskModel& m, const Schedule& s, const PlanContext& ctx,
                                double tol) {
  const int n = m.task_count();
  if (s.worker_of.size() != u(n) || s.start_of.size() != u(n) || s.end_of.size() != u(n) ||
      s.by_worker.size() != u(m.worker_count()))
    return "schedule vectors do not match the model's sizes";
  std::vector<int> listed(u(n), 0);
  for (int w = 0; w < m.worker_count(); ++w) {
    const auto& list = s.by_worker[u(w)];
    for (std::size_t k = 0; k < list.size(); ++k) {
      const ScheduledTask& e = list[k];
      if (e.task < 0 || e.task >= n) return "a schedule entry names no task";
      ++listed[u(e.task)];
      const std::string& name = m.tasks[u(e.task)].name;
      if (e.worker != w || s.worker_of[u(e.task)] != w)
        return fmt::format("task '{}' is listed under the wrong worker", name);
      if (std::abs(e.start - s.start_of[u(e.task)]) > tol ||
          std::abs(e.end - s.end_of[u(e.task)]) > tol)
        return fmt::format("task '{}': list and per-task times differ", name);
      if (k > 0 && e.start < list[k - 1].end - tol)
        return fmt::format("tasks '{}' and '{}' overlap on worker '{}'",
                           m.tasks[u(list[k - 1].task)].name, name, m.workers[u(w)].name);
      if (e.start < ctx.ready(w) - tol)
        return fmt::format("task '{}' starts before worker '{}' is free", name,
                           m.workers[u(w)].name);
    }
  }
  double mk = ctx.now, cost = 0.0;
  for (int w = 0; w < m.worker_count(); ++w) mk = std::max(mk, ctx.ready(w));
  for (int i = 0; i < n; ++i) {
    const std::string& name = m.tasks[u(i)].name;
    if (!ctx.is_pending(i)) {
      if (s.worker_of[u(i)] >= 0 || listed[u(i)] != 0)
        return fmt::format("task '{}' is not pending but planned", name);
      continue;
    }
    if (listed[u(i)] != 1 || s.worker_of[u(i)] < 0)
      return fmt::format("task '{}' is planned {} times", name, listed[u(i)]);
    const int w = s.worker_of[u(i)];
    if (!ctx.allowed(m, i, w))
      return fmt::format("task '{}' is on worker '{}', who may not do it", name,
                         m.workers[u(w)].name);
    if (std::abs(s.end_of[u(i)] - s.start_of[u(i)] - m.duration(i, w)) > tol)
      return fmt::format("task '{}' does not last its duration", name);
    if (s.start_of[u(i)] < ctx.release(i) - tol)
      return fmt::format("task '{}' starts before its release time", name);
    for (int p : m.tasks[u(i)].predecessors)
      if (ctx.is_pending(p) && s.start_of[u(i)] < s.end_of[u(p)] - tol)
        return fmt::format("task '{}' starts before its predecessor '{}' ends", name,
                           m.tasks[u(p)].name);
    mk = std::max(mk, s.end_of[u(i)]);
    cost += m.cost(i, w);
  }
  if (std::abs(mk - s.makespan) > tol)
    return fmt::format("makespan {} differs from the last end {}", s.makespan, mk);
  if (std::abs(cost - s.cost) > tol * std::max(1.0, cost))
    return fmt::format("cost {} differs from the assignment's {}", s.cost, cost);
  return {};
}

}  // namespace tandem::scheduling
