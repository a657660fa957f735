#include "tandem/scheduling/line_simulation.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"
#include "tandem/core/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <fmt/format.h>

namespace tandem::scheduling {

namespace {
constexpr double kEps = 1e-9;
std::size_t u(int i) { return static_cast<std::size_t>(i); }

/// A reference hand path: minimum-jerk reaches between seeded waypoints in a 0.6 m box.
struct HandPath {
  std::vector<Vec3> points;
  Vec3 at(double s) const {  // s in [0, 1] over the whole task
    const double x = std::clamp(s, 0.0, 1.0) * static_cast<double>(points.size() - 1);
    const auto k = std::min(static_cast<std::size_t>(x), points.size() - 2);
    return points[k] + (points[k + 1] - points[k]) * minimum_jerk_shape(x - static_cast<double>(k));
  }
};

const LineSimParams& checked(const TaskModel& m, const Schedule& plan, const LineSimParams& p) {
  validate_params(p, "LineSimParams");
  if (p.pause_min > p.pause_max)
    throw ConfigError("LineSimParams", "pause_min", fmt::format("{}", p.pause_min),
                      "pause_min <= pause_max");
  if (!plan.feasible() || plan.worker_of.size() != u(m.task_count()) ||
      plan.by_worker.size() != u(m.worker_count()))
    throw ConfigError("LineSimulation", "plan", "infeasible", "a feasible plan of the model");
  return p;
}

std::vector<HandPath> make_paths(const TaskModel& m) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> box(-0.3, 0.3);
  std::vector<HandPath> paths;
  for (int i = 0; i < m.task_count(); ++i) {
    HandPath hp;
    const int reaches = 3 + i % 4;
    for (int k = 0; k <= reaches; ++k)
      hp.points.emplace_back(box(rng), box(rng), 0.2 + box(rng) / 3);
    paths.push_back(hp);
  }
  return paths;
}

/// Per task, OE-DTW on the reference execution at the nominal pace of the first person able
/// to do it, sampled at the tracker period (nullptr: no person can do the task).
std::vector<std::unique_ptr<OeDtw>> make_predictors(const TaskModel& m,
                                                    const std::vector<HandPath>& paths,
                                                    double sample_period) {
  std::vector<std::unique_ptr<OeDtw>> dtw;
  for (int i = 0; i < m.task_count(); ++i) {
    int h = -1;
    for (int w = 0; w < m.worker_count(); ++w)
      if (h < 0 && m.workers[u(w)].kind == WorkerKind::human && m.can_do(i, w)) h = w;
    if (h < 0) {
      dtw.emplace_back(nullptr);
      continue;
    }
    const double d = m.duration(i, h);
    std::vector<Vec3> ref;
    std::vector<double> t;
    for (double tau = 0.0; tau <= d + kEps; tau += sample_period) {
      ref.push_back(paths[u(i)].at(tau / d));
      t.push_back(tau);
    }
    dtw.emplace_back(std::make_unique<OeDtw>(ref, t));
  }
  return dtw;
}
}  // namespace

struct LineSimulation::Impl {
  const TaskModel& m;
  Schedule plan;
  PlannerService& layer1;
  LineSimParams p;
  std::vector<HandPath> paths;  // per task
  std::vector<int> humans;
  Coordinator coord;  // layer 2 (the method is set per cycle)

  Impl(const TaskModel& model, Schedule s, PlannerService& l1, const LineSimParams& params)
      : m(model),
        plan(std::move(s)),
        layer1(l1),
        p(checked(model, plan, params)),
        paths(make_paths(model)),
        coord(model, make_predictors(model, paths, p.sample_period),
              {Method::two_layer, p.max_robot_failures}) {
    for (int w = 0; w < m.worker_count(); ++w)
      if (coord.is_human(w)) humans.push_back(w);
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

  // What the simulated worker really does (the coordinator knows start, nominal, prediction).
  struct Truth {
    double end = 0.0, active = 0.0;  // active: work time without the pause
    bool fails = false;
  };
  std::vector<Truth> truth(u(nw));
  std::vector<int> attempts(u(n), 0);
  std::vector<double> busy(u(nw), 0.0);
  std::vector<char> oop_decided(u(nw), 0);
  coord.begin_cycle(plan, method, 0.0);
  CycleMetrics out;
  double t = 0.0, next_tick = p.sample_period;

  auto start = [&](int w, int i, bool out_of_order, bool out_of_plan) {
    Truth& r = truth[u(w)];
    const double nominal = m.duration(i, w);
    r.fails = false;
    if (coord.is_human(w)) {
      r.active = nominal * factor[u(i)];
      r.end = t + r.active + pause[u(i)];
    } else {
      r.active = nominal;
      r.end = t + nominal;
      r.fails = fail_draw[u(i)][u(std::min(attempts[u(i)], 15))] < p.robot_failure_probability;
      ++attempts[u(i)];
    }
    if (out_of_plan)
      coord.out_of_plan(w, i, t);  // two_layer: requests a re-plan
    else
      coord.task_started(w, i, t);
    oop_decided[u(w)] = 0;
    out.executed.push_back({i, w, t, r.end, r.fails, out_of_order, out_of_plan});
  };
  auto do_replan = [&]() {
    const Schedule s = layer1.plan(m, coord.replan_context(t));
    ++out.replans;
    coord.apply_plan(s);
  };
  // An idle worker: what layer 2 (or greedy) dispatches, else for a person under a plan, once
  // per idle spell, maybe a ready task planned for a robot (the person's own choice).
  auto decide = [&](int w) {
    const Dispatch d = coord.next_dispatch(w, t);
    if (d.task >= 0) {
      start(w, d.task, d.out_of_order, false);
      out.dispatches += d.out_of_order ? 1 : 0;
      return true;
    }
    if (method == Method::greedy || !coord.is_human(w) || oop_decided[u(w)]) return false;
    oop_decided[u(w)] = 1;
    if (unif(choice_rng) >= p.out_of_plan_probability) return false;
    const int i = coord.out_of_plan_candidate(w);
    if (i < 0) return false;
    start(w, i, false, true);
    ++out.out_of_plan;
    return true;
  };

  int guard = 0, stuck = 0;
  while (coord.tasks_left() > 0 && ++guard < 10000000) {
    if (coord.replan_requested()) do_replan();
    bool changed = true;
    while (changed && !coord.replan_requested()) {
      changed = false;
      for (int w = 0; w < nw && !coord.replan_requested(); ++w)
        if (coord.running(w).task < 0) changed = decide(w) || changed;
    }
    if (coord.replan_requested()) continue;
    double next_end = kInf;
    for (int w = 0; w < nw; ++w)
      if (coord.running(w).task >= 0) next_end = std::min(next_end, truth[u(w)].end);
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
        const RunningTask& c = coord.running(h);
        if (c.task < 0 || !coord.has_predictor(c.task)) continue;
        const Truth& r = truth[u(h)];
        const double el = t - c.start;
        const double pause_start = r.active * pause_at[u(c.task)];
        const double act = el < pause_start ? el : std::max(pause_start, el - pause[u(c.task)]);
        const Vec3 hand = paths[u(c.task)].at(path_at(c.task, act / r.active)) +
                          Vec3(noise(noise_rng), noise(noise_rng), noise(noise_rng));
        coord.hand_sample(h, hand, t);
        out.end_estimates.push_back({t, c.task, h, c.start, c.start + c.nominal, c.predicted_end});
        const double frac = el / (r.end - c.start);
        if (frac >= 0.2 && frac <= 0.8) {
          out.prediction_abs_error_sum += std::abs(c.predicted_end - r.end);
          out.nominal_abs_error_sum += std::abs(c.start + c.nominal - r.end);
          ++out.prediction_samples;
        }
      }
      continue;
    }
    t = next_end;
    for (int w = 0; w < nw; ++w) {
      const Truth& r = truth[u(w)];
      if (coord.running(w).task < 0 || r.end > t + kEps) continue;
      busy[u(w)] += r.end - coord.running(w).start;
      if (r.fails) {
        ++out.robot_failures;
        coord.task_failed(w, t);  // two_layer: may request a re-plan
      } else {
        coord.task_finished(w, t);
      }
    }
  }
  out.completed = coord.tasks_left() == 0;
  out.cycle_time = t;
  for (int w = 0; w < nw; ++w)
    (coord.is_human(w) ? out.human_idle : out.robot_idle) += t - busy[u(w)];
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
