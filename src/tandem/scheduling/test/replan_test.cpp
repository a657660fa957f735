// Budgeted layer-1 re-planning (issue 18) against the proven optimum of solve_schedule().
#include "tandem/scheduling/replan.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include <gtest/gtest.h>

#include "random_model.hpp"

namespace tandem::scheduling {
namespace {

using testing::disrupt;
using testing::random_model;

constexpr double kReplanTol = 1e-5;  // s-equivalent; CBC's tolerances are far below this

// The budget is wall time: under the sanitizers the same work takes several times longer, so
// the quality claims are made for as much work as a Release build does in 0.1 s, and on fewer
// instances there (50 took 52 s under ASan + UBSan, 20 took 50 s on a loaded machine).
#if defined(__SANITIZE_ADDRESS__)
constexpr double kSlowdown = 5.0;
constexpr int kInstances = 10, kLargeInstances = 2;
#else
constexpr double kSlowdown = 1.0;
constexpr int kInstances = 50, kLargeInstances = 8;
#endif

struct Case {
  TaskModel model;
  Schedule plan;  // the plan in force: a budgeted plan of the whole cycle
  PlanContext ctx;
};

// Seeded instances: 6-20 tasks, 2-4 workers (a human, a robot, a second human, a second
// robot), precedences with edge probability 0.3, re-planned at 15-45 % of the plan with the
// running tasks overrunning and, in half of them, a robot that failed one of its tasks.
Case make_case(std::mt19937& rng, int k) {
  Case c;
  const int n = 6 + (k * 7) % 15, workers = 2 + k % 3;
  c.model = random_model(rng, n, workers, 0.3);
  ReplanParams p;
  p.budget = 0.1 * kSlowdown;
  c.plan = replan_schedule(c.model, {}, greedy_schedule(c.model), p).schedule;
  c.ctx = disrupt(rng, c.model, c.plan);
  return c;
}

TEST(Replan, WithinTwoPercentOfTheOptimumOnFiftyRandomInstances) {
  std::mt19937 rng(18);
  ReplanParams p;
  p.budget = 0.1 * kSlowdown;
  int within = 0, proven = 0;
  double max_gap = 0.0, max_seconds = 0.0;
  for (int k = 0; k < kInstances; ++k) {
    const Case c = make_case(rng, k);
    const Schedule opt = solve_schedule(c.model, c.ctx);
    ASSERT_TRUE(opt.proven_optimal) << "instance " << k;
    const ReplanResult r = replan_schedule(c.model, c.ctx, c.plan, p);
    ASSERT_TRUE(r.schedule.feasible()) << "instance " << k;
    EXPECT_EQ(schedule_violations(c.model, r.schedule, c.ctx), "") << "instance " << k;
    EXPECT_LE(r.objective, r.incumbent_objective + kReplanTol) << "instance " << k;
    EXPECT_NEAR(r.objective, r.schedule.objective, kReplanTol);
    // The bound is a proven one: never above the true optimum.
    EXPECT_LE(r.best_bound, opt.objective + kReplanTol) << "instance " << k;
    if (r.proven_optimal) {
      EXPECT_NEAR(r.objective, opt.objective, kReplanTol) << "instance " << k;
    }
    const double gap = (r.objective - opt.objective) / opt.objective;
    EXPECT_GE(gap, -kReplanTol) << "instance " << k << ": better than the optimum";
    std::printf(
        "instance %2d: %2d tasks, %d workers: optimum %8.3f, re-plan %8.3f (incumbent "
        "%8.3f), gap to optimum %6.3f %%, reported gap %6.3f %%, %s, %.3f s\n",
        k, c.model.task_count(), c.model.worker_count(), opt.objective, r.objective,
        r.incumbent_objective, 100.0 * gap, 100.0 * r.relative_gap,
        r.proven_optimal ? "proven optimal" : "not proven", r.seconds);
    within += gap <= 0.02 ? 1 : 0;
    proven += r.proven_optimal ? 1 : 0;
    max_gap = std::max(max_gap, gap);
    max_seconds = std::max(max_seconds, r.seconds);
  }
  std::printf(
      "within 2 %% of the optimum: %d of %d, max gap %.3f %%, proven optimal %d, "
      "longest re-plan %.3f s (budget %.3f s)\n",
      within, kInstances, 100.0 * max_gap, proven, max_seconds, p.budget);
  EXPECT_GE(within, (9 * kInstances + 9) / 10);  // >= 90 %
  // Only a guard that the budget reaches CBC at all (unbudgeted, instances like these took up
  // to 1.05 s): how close a re-plan keeps to its budget is measured in BM_Replan, not here,
  // where a loaded machine's waits for a core would count (146 ms for 100 once, at load 5).
  EXPECT_LT(max_seconds, 5.0 * p.budget);
}

// The measurement behind ReplanParams' CBC settings (docs/scheduling.md), not a check: run with
// --gtest_also_run_disabled_tests --gtest_filter='Replan.DISABLED_SettingsTable'.
TEST(Replan, DISABLED_SettingsTable) {
  std::mt19937 rng(18);
  std::vector<Case> cases;
  std::vector<double> opt;
  for (int k = 0; k < 50; ++k) {
    cases.push_back(make_case(rng, k));
    opt.push_back(solve_schedule(cases.back().model, cases.back().ctx).objective);
  }
  struct Setting {
    bool cuts, heuristics, local_search;
  };
  for (const Setting& g :
       {Setting{true, true, false}, Setting{true, false, false}, Setting{false, true, false},
        Setting{false, false, false}, Setting{false, true, true}, Setting{false, false, true}}) {
    ReplanParams p;
    p.cuts = g.cuts;
    p.heuristics = g.heuristics;
    p.local_search = g.local_search;
    int within = 0, proven = 0;
    double max_gap = 0.0;
    std::vector<double> t;
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const ReplanResult r = replan_schedule(cases[k].model, cases[k].ctx, cases[k].plan, p);
      const double gap = (r.objective - opt[k]) / opt[k];
      within += gap <= 0.02 ? 1 : 0;
      proven += r.proven_optimal ? 1 : 0;
      max_gap = std::max(max_gap, gap);
      t.push_back(r.seconds);
    }
    std::sort(t.begin(), t.end());
    std::printf(
        "cuts %d heuristics %d local search %d: within 2 %% %d/50, max gap %.2f %%, "
        "proven %d, time p50 %.3f s max %.3f s\n",
        g.cuts, g.heuristics, g.local_search, within, 100.0 * max_gap, proven, t[t.size() / 2],
        t.back());
  }
}

TEST(Replan, NeverWorseThanItsIncumbentWhateverTheBudget) {
  std::mt19937 rng(7);
  for (int k = 0; k < kLargeInstances; ++k) {
    const Case c = make_case(rng, 3 * k + 2);  // the larger instances
    // The optimum of the disrupted context as the plan in force: nothing can beat it, and a
    // plan that came back worse would show here.
    const Schedule opt = solve_schedule(c.model, c.ctx);
    ASSERT_TRUE(opt.proven_optimal);
    for (double budget : {0.001, 0.005, 0.02, 0.1}) {
      ReplanParams p;
      p.budget = budget * kSlowdown;
      const ReplanResult r = replan_schedule(c.model, c.ctx, opt, p);
      EXPECT_NEAR(r.incumbent_objective, opt.objective, kReplanTol) << "instance " << k;
      EXPECT_NEAR(r.objective, opt.objective, kReplanTol)
          << "instance " << k << ", budget " << budget;
      EXPECT_EQ(schedule_violations(c.model, r.schedule, c.ctx), "");
      // And from the stale plan in force, for every budget.
      const ReplanResult s = replan_schedule(c.model, c.ctx, c.plan, p);
      EXPECT_LE(s.objective, s.incumbent_objective + kReplanTol) << "instance " << k;
      EXPECT_GE(s.objective, opt.objective - kReplanTol) << "instance " << k;
      EXPECT_EQ(schedule_violations(c.model, s.schedule, c.ctx), "");
    }
  }
}

TEST(Replan, OneMillisecondBudgetReturnsTheIncumbentWithItsGap) {
  const TaskModel m =
      load_task_model(std::string(TANDEM_DATA_DIR) + "/scenarios/tasks/material-loading.yaml");
  const Schedule plan = solve_schedule(m);
  ASSERT_TRUE(plan.proven_optimal);
  // At 10 % of the cycle the running human tasks take 50 % longer and the robot has failed
  // its next task.
  const PlanContext ctx = testing::overrun_and_robot_failure(m, plan, 0.1);
  const Schedule opt = solve_schedule(m, ctx);
  ASSERT_TRUE(opt.proven_optimal);
  ReplanParams p;
  p.budget = 0.001;
  const auto t0 = std::chrono::steady_clock::now();
  const ReplanResult r = replan_schedule(m, ctx, plan, p);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "material loading, 1 ms budget: %.4f s, objective %.2f (incumbent %.2f, optimum "
      "%.2f), bound %.2f, reported gap %.2f %%\n",
      wall, r.objective, r.incumbent_objective, opt.objective, r.best_bound,
      100.0 * r.relative_gap);
  EXPECT_FALSE(r.solver_ran);
  EXPECT_EQ(schedule_violations(m, r.schedule, ctx), "");
  EXPECT_LE(r.objective, r.incumbent_objective + kReplanTol);
  EXPECT_NEAR(r.objective, r.start_objective, kReplanTol);
  EXPECT_GT(r.objective, opt.objective + 1.0);  // not optimal: a real gap to report
  EXPECT_FALSE(r.proven_optimal);
  EXPECT_EQ(r.schedule.status, Status::not_converged);
  EXPECT_LE(r.best_bound, opt.objective + kReplanTol);
  EXPECT_GT(r.relative_gap, 0.0);
  EXPECT_NEAR(r.relative_gap, (r.objective - r.best_bound) / r.objective, 1e-12);
  // The wall time is printed only: solver_ran above checks that nothing but the start was done.
}

TEST(Replan, AdjustedPlanKeepsAssignmentAndOrderAndRepairsAForbiddenWorker) {
  // Two tasks a -> b on the robot, c on the human; the robot may no longer do b.
  TaskModel m;
  m.workers = {{"human", WorkerKind::human}, {"robot", WorkerKind::robot}};
  for (const char* name : {"a", "b", "c"}) {
    Task t;
    t.name = name;
    t.options = {TaskOption{4.0, {}}, TaskOption{2.0, {}}};
    m.tasks.push_back(t);
  }
  m.tasks[1].predecessors = {0};
  const Schedule plan = build_schedule(m, {0, 2, 1}, {1, 1, 0}, {});
  // At t = 1 a runs on the robot (until its planned 2 s, overrun to 3 s), c runs on the human.
  std::vector<double> end = plan.end_of;
  end[0] = 3.0;
  PlanContext ctx = context_at(m, plan, 1.0, end);
  EXPECT_EQ(ctx.pending, (std::vector<char>{0, 1, 0}));
  EXPECT_DOUBLE_EQ(ctx.worker_ready[1], 3.0);
  EXPECT_DOUBLE_EQ(ctx.worker_ready[0], 4.0);  // c: 0..4 on the human
  EXPECT_DOUBLE_EQ(ctx.release(1), 3.0);
  Schedule adj = adjust_plan(m, plan, ctx);
  EXPECT_EQ(schedule_violations(m, adj, ctx), "");
  EXPECT_EQ(adj.worker_of[1], 1);
  EXPECT_DOUBLE_EQ(adj.start_of[1], 3.0);
  ctx.forbidden = {0, 0, 0, 1, 0, 0};
  adj = adjust_plan(m, plan, ctx);
  EXPECT_EQ(schedule_violations(m, adj, ctx), "");
  EXPECT_EQ(adj.worker_of[1], 0);
  EXPECT_DOUBLE_EQ(adj.start_of[1], 4.0);  // after c on the human
  // The re-plan has nothing to choose: b on the human at 4 s, c = 8, cost 0.
  const ReplanResult r = replan_schedule(m, ctx, plan);
  EXPECT_TRUE(r.proven_optimal);
  EXPECT_NEAR(r.objective, 8.0, kReplanTol);
}

TEST(Replan, InfeasibleWhenAPendingTaskHasNoAllowedWorker) {
  TaskModel m;
  m.workers = {{"human", WorkerKind::human}, {"robot", WorkerKind::robot}};
  Task t;
  t.name = "screw";
  t.options = {std::nullopt, TaskOption{5.0, {}}};
  m.tasks.push_back(t);
  PlanContext ctx;
  ctx.forbidden = {0, 1};
  const ReplanResult r = replan_schedule(m, ctx, greedy_schedule(m));
  EXPECT_EQ(r.schedule.status, Status::infeasible);
  EXPECT_FALSE(r.schedule.feasible());
}

TEST(Replan, LowerBoundHoldsAndIsTightWithoutChoice) {
  std::mt19937 rng(3);
  for (int k = 0; k < 10; ++k) {
    const TaskModel m = random_model(rng, 6, 2, 0.3);
    EXPECT_LE(plan_lower_bound(m, {}), testing::brute_force_optimum(m) + kReplanTol) << k;
  }
  // One worker, a chain: the bound is the sum of the durations.
  TaskModel m;
  m.workers = {{"robot", WorkerKind::robot}};
  for (int i = 0; i < 3; ++i) {
    Task t;
    t.name = "t";
    t.name += std::to_string(i);
    t.options = {TaskOption{1.0 + i, {}}};
    if (i > 0) t.predecessors = {i - 1};
    m.tasks.push_back(t);
  }
  EXPECT_NEAR(plan_lower_bound(m, {}), 6.0, 1e-12);
}

}  // namespace
}  // namespace tandem::scheduling
