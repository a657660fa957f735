// Line simulation: every executed cycle is a valid execution (each task once, precedences,
// no overlap), runs are reproducible, and without variability the static plan is replayed.
#include "tandem/scheduling/line_simulation.hpp"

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

}  // namespace
}  // namespace tandem::scheduling
