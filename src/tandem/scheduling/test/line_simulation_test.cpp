// Line simulation: every executed cycle is a valid execution (each task once, precedences,
// no overlap), runs are reproducible, and without variability the static plan is replayed.
#include "tandem/scheduling/line_simulation.hpp"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace tandem::scheduling {
namespace {

TaskModel counterweight() {
  return load_task_model(std::string(TANDEM_DATA_DIR) + "/scenarios/tasks/counterweight-line.yaml");
}

/// Empty when the trace executes every task once successfully, respects precedences and
/// never runs two tasks at once on a worker.
std::string trace_violations(const TaskModel& m, const CycleMetrics& c) {
  std::vector<int> ok(static_cast<std::size_t>(m.task_count()), 0);
  std::vector<double> end(static_cast<std::size_t>(m.task_count()), 0.0);
  for (const auto& e : c.executed) {
    if (!m.can_do(e.task, e.worker)) return "task on a worker that cannot do it";
    if (!e.failed)
      ++ok[static_cast<std::size_t>(e.task)], end[static_cast<std::size_t>(e.task)] = e.end;
  }
  for (int i = 0; i < m.task_count(); ++i)
    if (ok[static_cast<std::size_t>(i)] != 1)
      return "task " + m.tasks[static_cast<std::size_t>(i)].name + " not done exactly once";
  double last = 0.0;
  for (const auto& e : c.executed) {
    last = std::max(last, e.end);
    for (int p : m.tasks[static_cast<std::size_t>(e.task)].predecessors)
      if (e.start < end[static_cast<std::size_t>(p)] - 1e-9)
        return "precedence violated by " + m.tasks[static_cast<std::size_t>(e.task)].name;
    for (const auto& f : c.executed)
      if (&f != &e && f.worker == e.worker && f.start < e.end - 1e-9 && e.start < f.end - 1e-9)
        return "overlap on a worker";
  }
  if (std::abs(last - c.cycle_time) > 1e-9) return "cycle time is not the last end";
  return {};
}

TEST(LineSimulation, EveryMethodProducesValidReproducibleCycles) {
  const TaskModel m = counterweight();
  MilpParams mp;
  mp.max_nodes = 200;
  MilpPlannerService layer1(mp);
  LineSimParams p;
  p.robot_failure_probability = 0.3;  // make failures and re-plans happen in few cycles
  p.out_of_plan_probability = 0.5;
  LineSimulation sim(m, solve_schedule(m), layer1, p);
  int replans = 0, failures = 0, oop = 0;
  for (Method me : {Method::static_plan, Method::two_layer, Method::greedy})
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const CycleMetrics c = sim.run_cycle(me, seed);
      ASSERT_TRUE(c.completed);
      EXPECT_EQ(trace_violations(m, c), "") << to_string(me) << " seed " << seed;
      EXPECT_GE(c.robot_idle, -1e-9);
      EXPECT_GE(c.human_idle, -1e-9);
      const CycleMetrics again = sim.run_cycle(me, seed);
      EXPECT_EQ(again.cycle_time, c.cycle_time);
      EXPECT_EQ(again.replans, c.replans);
      if (me == Method::two_layer) replans += c.replans;
      failures += c.robot_failures;
      oop += c.out_of_plan;
    }
  EXPECT_GT(replans, 0);  // the scenario exercises layer 1 re-planning
  EXPECT_GT(failures, 0);
  EXPECT_GT(oop, 0);
  EXPECT_EQ(layer1.calls(), replans * 2);  // each two_layer cycle ran twice
}

TEST(LineSimulation, WithoutVariabilityTheStaticPlanIsReplayed) {
  const TaskModel m = counterweight();
  MilpPlannerService layer1;
  LineSimParams p;
  p.human_sigma = p.human_pace_sigma = p.pause_probability = 0.0;
  p.robot_failure_probability = p.out_of_plan_probability = 0.0;
  const Schedule plan = solve_schedule(m);
  LineSimulation sim(m, plan, layer1, p);
  for (Method me : {Method::static_plan, Method::two_layer}) {
    const CycleMetrics c = sim.run_cycle(me, 3);
    EXPECT_NEAR(c.cycle_time, plan.makespan, 1e-9) << to_string(me);
    EXPECT_EQ(c.replans, 0);
  }
}

TEST(LineSimulation, OeDtwPredictsHumanFinishBetterThanTheNominalDuration) {
  const TaskModel m = counterweight();
  MilpPlannerService layer1;
  LineSimParams p;
  p.human_pace_sigma = 0.3;  // operators clearly slower or faster than nominal
  p.robot_failure_probability = p.out_of_plan_probability = 0.0;
  LineSimulation sim(m, solve_schedule(m), layer1, p);
  double dtw = 0.0, nominal = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const CycleMetrics c = sim.run_cycle(Method::static_plan, seed);
    dtw += c.prediction_abs_error_sum;
    nominal += c.nominal_abs_error_sum;
  }
  EXPECT_LT(dtw, 0.7 * nominal);
}

// Layer 2 on people whose pace varies within a task (pauses and speed changes along the hand
// path), not only a uniform time-scaling of the reference, for which OE-DTW's rate estimate is
// right by construction. Same seeds, same per-task durations in both settings (the within-task
// pace comes from its own stream); no robot failures or out-of-plan tasks, so the dispatches of
// layer 2 are the only difference between the methods.
struct PaceFigures {
  double dtw_error = 0.0, nominal_error = 0.0;  // s, mean |predicted - true end| at 20-80 %
  double idle_static = 0.0, idle_two_layer = 0.0;  // s, robot idle per cycle
};
PaceFigures pace_figures(const TaskModel& m, const LineSimParams& p, int cycles) {
  MilpPlannerService layer1;
  LineSimulation sim(m, solve_schedule(m), layer1, p);
  PaceFigures f;
  long samples = 0;
  for (int c = 1; c <= cycles; ++c) {
    const auto seed = static_cast<std::uint64_t>(c);
    const CycleMetrics two = sim.run_cycle(Method::two_layer, seed);
    const CycleMetrics stat = sim.run_cycle(Method::static_plan, seed);
    f.dtw_error += two.prediction_abs_error_sum;
    f.nominal_error += two.nominal_abs_error_sum;
    samples += two.prediction_samples;
    f.idle_two_layer += two.robot_idle / cycles;
    f.idle_static += stat.robot_idle / cycles;
  }
  f.dtw_error /= static_cast<double>(samples);
  f.nominal_error /= static_cast<double>(samples);
  return f;
}

TEST(LineSimulation, OeDtwUnderUniformAndVaryingPaceWithinATask) {
  const TaskModel m = counterweight();
  LineSimParams uniform;
  uniform.human_pace_sigma = 0.3;  // operators clearly slower or faster than nominal
  uniform.pause_probability = 0.0;
  uniform.robot_failure_probability = uniform.out_of_plan_probability = 0.0;
  constexpr int kCycles = 20;  // seeds 1..20
  PaceFigures f[2][2];         // [within-task speed changes][pauses]
  for (int ws = 0; ws < 2; ++ws)
    for (int pp = 0; pp < 2; ++pp) {
      LineSimParams q = uniform;
      q.within_task_sigma = ws ? 0.5 : 0.0;  // five stretches at 0.6x-1.6x the task's pace (1 sigma)
      q.pause_probability = pp ? 0.3 : 0.0;  // a 5-20 s pause at 20-80 % of 30 % of the tasks
      f[ws][pp] = pace_figures(m, q, kCycles);
      std::printf("within-task sigma %.1f, pauses %.1f: predicted end OE-DTW %.2f s, nominal %.2f s; "
                  "robot idle static %.1f s, two-layer %.1f s\n",
                  q.within_task_sigma, q.pause_probability, f[ws][pp].dtw_error,
                  f[ws][pp].nominal_error, f[ws][pp].idle_static, f[ws][pp].idle_two_layer);
    }
  const PaceFigures& u = f[0][0];
  const PaceFigures& v = f[1][1];
  // Uniform time-scaling: the rate estimate is exact but for the match's quantisation (0.1 s
  // samples, scaled by the pace) and the 5 mm tracker noise: measured 0.18 s (nominal 3.2 s).
  EXPECT_LT(u.dtw_error, 0.5);
  EXPECT_LT(u.dtw_error, 0.2 * u.nominal_error);
  // Pace varying within the task: the remaining time is scaled by the pace so far, which the
  // rest of the task does not keep (oe_dtw_test's KnownAnswerForAPauseAtTheStart): measured
  // 4.8 s, 27x the uniform case; still about half the nominal-duration error (10.3 s).
  EXPECT_GT(v.dtw_error, 5.0 * u.dtw_error);
  EXPECT_LT(v.dtw_error, 0.7 * v.nominal_error);
  // Each source alone hurts too (measured 1.9 s for speed changes, 4.1 s for pauses).
  EXPECT_GT(f[1][0].dtw_error, 3.0 * u.dtw_error);
  EXPECT_GT(f[0][1].dtw_error, 3.0 * u.dtw_error);
  RecordProperty("uniform_oe_dtw_end_error_s", std::to_string(u.dtw_error));
  RecordProperty("varying_oe_dtw_end_error_s", std::to_string(v.dtw_error));
}

}  // namespace
}  // namespace tandem::scheduling
