#include "tandem/scheduling/line_simulation.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"
#include "tandem/core/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <random>

#include <fmt/format.h>

namespace tandem::scheduling {

const char* to_string(Method m) noexcept {
  switch (m) {
    case Method::static_plan:
      return "static";
    case Method::two_layer:
      return "two_layer";
    case Method::greedy:
      return "greedy";
  }
  return "?";
}

namespace {
constexpr double kEps = 1e-9;
std::size_t u(int i) { return static_cast<std::size_t>(i); }

/// Minimum-jerk blend 0..1.

/// A reference hand path: minimum-jerk reaches between seeded waypoints in a 0.6 m box.
struct HandPath {
  std::vector<Vec3> points;
  Vec3 at(double s) const {  // s in [0, 1] over the whole task
    const double x = std::clamp(s, 0.0, 1.0) * static_cast<double>(points.size() - 1);
    const auto k = std::min(static_cast<std::size_t>(x), points.size() - 2);
    return points[k] + (points[k + 1] - points[k]) * minimum_jerk_shape(x - static_cast<double>(k));
  }
};
}  // namespace

struct LineSimulation::Impl {
  const TaskModel& m;
  Schedule plan;
  PlannerService& layer1;
  LineSimParams p;
  std::vector<std::vector<char>> reach;
  std::vector<double> tail, dmin;
  std::vector<HandPath> paths;              // per task
  std::vector<std::unique_ptr<OeDtw>> dtw;  // per task a person can do
  std::vector<int> humans, robots;

  Impl(const TaskModel& model, Schedule s, PlannerService& l1, const LineSimParams& params)
      : m(model), plan(std::move(s)), layer1(l1), p(params) {
    validate_params(p, "LineSimParams");
    if (p.pause_min > p.pause_max)
      throw ConfigError("LineSimParams", "pause_min", fmt::format("{}", p.pause_min),
                        "pause_min <= pause_max");
    if (!plan.feasible() || plan.worker_of.size() != u(m.task_count()))
      throw ConfigError("LineSimulation", "plan", "infeasible", "a feasible plan of the model");
    reach = m.transitive_predecessors();
    tail = tail_lengths(m);
    dmin.assign(u(m.task_count()), kInf);
    for (int w = 0; w < m.worker_count(); ++w)
      (m.workers[u(w)].kind == WorkerKind::human ? humans : robots).push_back(w);
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> box(-0.3, 0.3);
    for (int i = 0; i < m.task_count(); ++i) {
      for (int w = 0; w < m.worker_count(); ++w)
        if (m.can_do(i, w)) dmin[u(i)] = std::min(dmin[u(i)], m.duration(i, w));
      HandPath hp;
      const int reaches = 3 + i % 4;
      for (int k = 0; k <= reaches; ++k)
        hp.points.emplace_back(box(rng), box(rng), 0.2 + box(rng) / 3);
      paths.push_back(hp);
      // Reference execution at the nominal pace of the first person able to do the task.
      int h = -1;
      for (int w : humans)
        if (h < 0 && m.can_do(i, w)) h = w;
      if (h < 0) {
        dtw.emplace_back(nullptr);
        continue;
      }
      const double d = m.duration(i, h);
      std::vector<Vec3> ref;
      std::vector<double> t;
      for (double tau = 0.0; tau <= d + kEps; tau += p.sample_period) {
        ref.push_back(hp.at(tau / d));
        t.push_back(tau);
      }
      dtw.emplace_back(std::make_unique<OeDtw>(ref, t));
    }
  }

  CycleMetrics run(Method method, std::uint64_t seed);
};

LineSimulation::LineSimulation(const TaskModel& m, Schedule plan, PlannerService& layer1,
                               const LineSimParams& p)
    : impl_(std::make_unique<Impl>(m, std::move(plan), layer1, p)) {}
LineSimulation::~LineSimulation() = default;
CycleMetrics LineSimulation::run_cycle(Method method, std::uint64_t seed) {
  return impl_->run(method, seed);
}

CycleMetrics LineSimulation::Impl::run(Method method, std::uint64_t seed) {
  const int n = m.task_count(), nw = m.worker_count();
  // Draws of this cycle, independent of the method.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  const double pace = std::exp(p.human_pace_sigma * normal(rng));
  std::vector<double> factor(u(n)), pause(u(n), 0.0), pause_at(u(n), 0.0);
  std::vector<std::vector<double>> fail_draw(u(n), std::vector<double>(16));
  for (int i = 0; i < n; ++i) {
    factor[u(i)] = pace * std::exp(p.human_sigma * normal(rng));
    if (unif(rng) < p.pause_probability) {
      pause[u(i)] = p.pause_min + (p.pause_max - p.pause_min) * unif(rng);
      pause_at[u(i)] = 0.2 + 0.6 * unif(rng);
    } else {
      unif(rng), unif(rng);  // keep the stream aligned
    }
    for (auto& f : fail_draw[u(i)]) f = unif(rng);
  }
  // Within-task pace (own stream, so the draws above are those of a uniform-pace run): per task,
  // the working time spent on each of K equal stretches of the path, ∝ 1/speed, summing to 1.
  const int segs = p.within_task_sigma > 0.0 ? p.pace_segments : 1;
  std::vector<std::vector<double>> seg_time(u(n), std::vector<double>(u(segs), 1.0 / segs));
  if (p.within_task_sigma > 0.0) {
    std::mt19937_64 pace_rng(seed ^ 0x2545f4914f6cdd1dULL);
    std::normal_distribution<double> z(0.0, 1.0);
    for (auto& st : seg_time) {
      double sum = 0.0;
      for (auto& x : st) sum += x = std::exp(-p.within_task_sigma * z(pace_rng));
      for (auto& x : st) x /= sum;
    }
  }
  // Path parameter (0..1) reached after working fraction f of task i.
  auto path_at = [&](int i, double f) {
    const auto& st = seg_time[u(i)];
    double acc = 0.0;
    f = std::clamp(f, 0.0, 1.0);
    for (int k = 0; k < segs; ++k) {
      const double d = st[u(k)];
      if (f <= acc + d || k == segs - 1)
        return (k + std::clamp((f - acc) / d, 0.0, 1.0)) / segs;
      acc += d;
    }
    return 1.0;
  };
  std::mt19937_64 choice_rng(seed ^ 0x9e3779b97f4a7c15ULL);  // out-of-plan decisions
  std::mt19937_64 noise_rng(seed ^ 0x5851f42d4c957f2dULL);
  // A scaled standard normal: std::normal_distribution requires sigma > 0, tracker_noise may be 0.
  auto noise = [&, standard = std::normal_distribution<double>(0.0, 1.0)](
                   std::mt19937_64& g) mutable { return p.tracker_noise * standard(g); };

  struct Running {
    int task = -1;
    double start = 0.0, end = 0.0, nominal = 0.0, active = 0.0;  // active: work time w/o pause
    bool fails = false;
    double predicted_end = 0.0;
    std::size_t exec_index = 0;
  };
  std::vector<Running> run(u(nw));
  std::vector<char> done(u(n), 0), started(u(n), 0), forbidden(u(n * nw), 0);
  std::vector<int> attempts(u(n), 0), failures(u(n), 0);
  std::vector<double> busy(u(nw), 0.0);
  std::vector<char> oop_decided(u(nw), 0);
  std::vector<std::deque<int>> queue(u(nw));
  for (int w = 0; w < nw; ++w)
    for (const auto& e : plan.by_worker[u(w)]) queue[u(w)].push_back(e.task);
  CycleMetrics out;
  double t = 0.0, next_tick = p.sample_period;
  int left = n;
  bool replan = false;

  auto is_human = [&](int w) { return m.workers[u(w)].kind == WorkerKind::human; };
  auto ready = [&](int i) {
    if (started[u(i)]) return false;
    for (int q : m.tasks[u(i)].predecessors)
      if (!done[u(q)]) return false;
    return true;
  };
  auto expected_end = [&](int w) {
    const Running& r = run[u(w)];
    if (r.task < 0) return t;
    return std::max(
        t, method == Method::two_layer && is_human(w) ? r.predicted_end : r.start + r.nominal);
  };
  auto remove_from_queues = [&](int i) {
    for (auto& q : queue) q.erase(std::remove(q.begin(), q.end(), i), q.end());
  };
  auto start = [&](int w, int i, bool out_of_order, bool out_of_plan) {
    Running& r = run[u(w)];
    r.task = i;
    r.start = t;
    r.nominal = m.duration(i, w);
    r.fails = false;
    if (is_human(w)) {
      r.active = r.nominal * factor[u(i)];
      r.end = t + r.active + pause[u(i)];
      if (dtw[u(i)]) dtw[u(i)]->reset();
    } else {
      r.active = r.nominal;
      r.end = t + r.nominal;
      r.fails = fail_draw[u(i)][u(std::min(attempts[u(i)], 15))] < p.robot_failure_probability;
      ++attempts[u(i)];
    }
    r.predicted_end = t + r.nominal;
    started[u(i)] = 1;
    oop_decided[u(w)] = 0;
    remove_from_queues(i);
    r.exec_index = out.executed.size();
    out.executed.push_back({i, w, t, r.end, r.fails, out_of_order, out_of_plan});
  };
  auto do_replan = [&]() {
    PlanContext ctx;
    ctx.now = t;
    ctx.pending.assign(u(n), 0);
    ctx.task_release.assign(u(n), t);
    ctx.worker_ready.assign(u(nw), t);
    ctx.forbidden = forbidden;
    for (int i = 0; i < n; ++i) ctx.pending[u(i)] = started[u(i)] ? 0 : 1;
    for (int w = 0; w < nw; ++w) {
      ctx.worker_ready[u(w)] = expected_end(w);
      const int rt = run[u(w)].task;
      if (rt < 0) continue;
      for (int i = 0; i < n; ++i)
        if (ctx.pending[u(i)] && reach[u(i)][u(rt)])
          ctx.task_release[u(i)] = std::max(ctx.task_release[u(i)], expected_end(w));
    }
    const Schedule s = layer1.plan(m, ctx);
    ++out.replans;
    if (!s.feasible() || s.by_worker.size() != u(nw)) return;
    for (int w = 0; w < nw; ++w) {
      queue[u(w)].clear();
      for (const auto& e : s.by_worker[u(w)]) queue[u(w)].push_back(e.task);
    }
  };

  auto decide_greedy = [&](int w) {
    std::vector<int> cand;
    for (int i = 0; i < n; ++i)
      if (ready(i) && m.can_do(i, w)) cand.push_back(i);
    std::stable_sort(cand.begin(), cand.end(), [&](int a, int b) {
      return tail[u(a)] + dmin[u(a)] > tail[u(b)] + dmin[u(b)];
    });
    for (int i : cand) {
      const double mine = t + m.duration(i, w);
      bool best = true;
      for (int v = 0; v < nw; ++v)
        if (v != w && m.can_do(i, v) && expected_end(v) + m.duration(i, v) < mine - kEps)
          best = false;
      if (best) {
        start(w, i, false, false);
        return true;
      }
    }
    return false;
  };
  auto decide_planned = [&](int w) {
    auto& q = queue[u(w)];
    if (is_human(w)) {
      if (!q.empty() && ready(q.front())) {
        start(w, q.front(), false, false);
        return true;
      }
      // Idle person: once per idle spell, may take a ready task planned for a robot.
      if (oop_decided[u(w)]) return false;
      oop_decided[u(w)] = 1;
      if (unif(choice_rng) >= p.out_of_plan_probability) return false;
      for (int r : robots)
        for (int i : queue[u(r)])
          if (ready(i) && m.can_do(i, w)) {
            start(w, i, false, true);
            ++out.out_of_plan;
            if (method == Method::two_layer) replan = true;
            return true;
          }
      return false;
    }
    if (method == Method::static_plan) {
      if (!q.empty() && ready(q.front())) {
        start(w, q.front(), false, false);
        return true;
      }
      return false;
    }
    DispatchState ds;
    ds.done = done;
    ds.started = started;
    ds.robot_queue.assign(q.begin(), q.end());
    ds.robot = w;
    ds.now = t;
    for (int h : humans) {
      ds.human_tasks.push_back(run[u(h)].task);
      ds.human_predicted_end.push_back(expected_end(h));
    }
    const DispatchDecision d = dispatch_robot_task(m, reach, ds);
    if (d.task < 0) return false;
    start(w, d.task, d.out_of_order, false);
    out.dispatches += d.out_of_order ? 1 : 0;
    return true;
  };

  int guard = 0, stuck = 0;
  while (left > 0 && ++guard < 10000000) {
    if (replan) {
      replan = false;
      do_replan();
    }
    bool changed = true;
    while (changed && !replan) {
      changed = false;
      for (int w = 0; w < nw && !replan; ++w)
        if (run[u(w)].task < 0)
          changed = (method == Method::greedy ? decide_greedy(w) : decide_planned(w)) || changed;
    }
    if (replan) continue;
    double next_end = kInf;
    for (const auto& r : run)
      if (r.task >= 0) next_end = std::min(next_end, r.end);
    if (!std::isfinite(next_end)) {
      // Nothing runs and nobody may start: a queue waits on a task planned for nobody (a
      // person took a robot task out of plan under the static plan). Re-plan the rest.
      if (++stuck > 3) break;
      do_replan();
      continue;
    }
    stuck = 0;
    if (next_tick < next_end - kEps) {
      // Tracker tick: OE-DTW updates for the running human tasks (the predicted finish moves;
      // layer 2 looks again at the top of the loop).
      t = next_tick;
      next_tick += p.sample_period;
      for (int h : humans) {
        Running& r = run[u(h)];
        if (r.task < 0 || !dtw[u(r.task)]) continue;
        const double el = t - r.start;
        const double pause_start = r.active * pause_at[u(r.task)];
        const double act = el < pause_start ? el : std::max(pause_start, el - pause[u(r.task)]);
        const Vec3 hand = paths[u(r.task)].at(path_at(r.task, act / r.active)) +
                          Vec3(noise(noise_rng), noise(noise_rng), noise(noise_rng));
        OeDtwEstimate e;
        if (dtw[u(r.task)]->update(hand, el, e) == Status::ok) r.predicted_end = t + e.remaining;
        const double frac = el / (r.end - r.start);
        if (frac >= 0.2 && frac <= 0.8) {
          out.prediction_abs_error_sum += std::abs(r.predicted_end - r.end);
          out.nominal_abs_error_sum += std::abs(r.start + r.nominal - r.end);
          ++out.prediction_samples;
        }
      }
      continue;
    }
    t = next_end;
    for (int w = 0; w < nw; ++w) {
      Running& r = run[u(w)];
      if (r.task < 0 || r.end > t + kEps) continue;
      busy[u(w)] += r.end - r.start;
      const int i = r.task;
      r.task = -1;
      if (r.fails) {
        ++out.robot_failures;
        ++failures[u(i)];
        started[u(i)] = 0;
        queue[u(w)].push_front(i);
        bool someone_else = false;
        for (int v = 0; v < nw; ++v) someone_else = someone_else || (v != w && m.can_do(i, v));
        if (method == Method::two_layer && failures[u(i)] >= p.max_robot_failures && someone_else &&
            !forbidden[u(i * nw + w)]) {
          forbidden[u(i * nw + w)] = 1;
          replan = true;
        }
      } else {
        done[u(i)] = 1;
        --left;
      }
    }
  }
  out.completed = left == 0;
  out.cycle_time = t;
  for (int w = 0; w < nw; ++w) (is_human(w) ? out.human_idle : out.robot_idle) += t - busy[u(w)];
  return out;
}

std::vector<MethodSummary> compare_methods(LineSimulation& sim, int cycles,
                                           std::uint64_t first_seed,
                                           const std::function<void(int, int)>& progress) {
  std::vector<MethodSummary> out;
  const int total = 3 * cycles;
  int done = 0;
  for (Method me : {Method::static_plan, Method::two_layer, Method::greedy}) {
    MethodSummary s;
    s.method = me;
    long samples = 0;
    for (int c = 0; c < cycles; ++c) {
      CycleMetrics r = sim.run_cycle(me, first_seed + static_cast<std::uint64_t>(c));
      s.cycle_time += r.cycle_time;
      s.robot_idle += r.robot_idle;
      s.human_idle += r.human_idle;
      s.replans += r.replans;
      s.dispatches += r.dispatches;
      s.incomplete += !r.completed;
      s.oe_dtw_end_error += r.prediction_abs_error_sum;
      s.nominal_end_error += r.nominal_abs_error_sum;
      samples += r.prediction_samples;
      s.cycles.push_back(std::move(r));
      if (progress) progress(++done, total);
    }
    const double k = cycles > 0 ? cycles : 1;
    for (double* v : {&s.cycle_time, &s.robot_idle, &s.human_idle, &s.replans, &s.dispatches})
      *v /= k;
    s.oe_dtw_end_error = samples ? s.oe_dtw_end_error / static_cast<double>(samples) : 0.0;
    s.nominal_end_error = samples ? s.nominal_end_error / static_cast<double>(samples) : 0.0;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace tandem::scheduling
