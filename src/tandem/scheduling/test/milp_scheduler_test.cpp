// Layer-1 MILP against exact enumeration, and the validity of its schedules.
#include "tandem/scheduling/milp_scheduler.hpp"

#include <gtest/gtest.h>

#include "random_model.hpp"

namespace tandem::scheduling {
namespace {

using testing::brute_force_optimum;
using testing::random_model;

constexpr double kTol = 1e-5;  // s; CBC's integrality and gap tolerances are far below this

TEST(MilpScheduler, OptimumEqualsBruteForceOnRandomInstances) {
  std::mt19937 rng(20240607);
  int checked = 0;
  for (int k = 0; k < 40; ++k) {
    const int n = 3 + k % 6;  // 3..8 tasks
    const int workers = k % 4 == 3 ? 3 : 2;
    const int nn = workers == 3 ? std::min(n, 6) : n;  // keep 3-worker enumeration small
    const TaskModel m = random_model(rng, nn, workers, 0.25 + 0.05 * (k % 3));
    validate_task_model(m);
    const Schedule s = solve_schedule(m);
    ASSERT_TRUE(s.proven_optimal) << "instance " << k;
    EXPECT_EQ(schedule_violations(m, s), "") << "instance " << k;
    const double truth = brute_force_optimum(m);
    EXPECT_NEAR(s.objective, truth, kTol) << "instance " << k << " (" << nn << " tasks)";
    EXPECT_LE(s.best_bound, s.objective + kTol);
    ++checked;
  }
  EXPECT_EQ(checked, 40);
}

TEST(MilpScheduler, OptimumEqualsBruteForceWhenReplanningMidCycle) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> t(0.0, 8.0), coin(0.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const TaskModel m = random_model(rng, 7, 2, 0.3);
    PlanContext ctx;
    ctx.now = t(rng);
    ctx.pending.assign(7, 1);
    ctx.task_release.assign(7, 0.0);
    // Drop the tasks without predecessors with probability 0.3 (they are "done").
    for (int i = 0; i < 7; ++i)
      if (m.tasks[static_cast<std::size_t>(i)].predecessors.empty() && coin(rng) < 0.3)
        ctx.pending[static_cast<std::size_t>(i)] = 0;
    for (int i = 0; i < 7; ++i)
      ctx.task_release[static_cast<std::size_t>(i)] = ctx.now + t(rng) * coin(rng);
    ctx.worker_ready = {ctx.now + t(rng), ctx.now};
    ctx.forbidden.assign(14, 0);
    for (int i = 0; i < 7; ++i)
      if (m.can_do(i, 0) && m.can_do(i, 1) && coin(rng) < 0.2)
        ctx.forbidden[static_cast<std::size_t>(i * 2 + 1)] = 1;  // the robot failed it
    const Schedule s = solve_schedule(m, ctx);
    ASSERT_TRUE(s.proven_optimal) << "instance " << k;
    EXPECT_EQ(schedule_violations(m, s, ctx), "") << "instance " << k;
    EXPECT_NEAR(s.objective, brute_force_optimum(m, ctx), kTol) << "instance " << k;
  }
}

TEST(MilpScheduler, NeverWorseThanGreedyAndFormulationOptionsAgree) {
  std::mt19937 rng(5);
  for (int k = 0; k < 10; ++k) {
    const TaskModel m = random_model(rng, 8, 2, 0.2);
    const Schedule a = solve_schedule(m);
    MilpParams p;
    p.warm_start = false;
    p.cuts = false;
    const Schedule b = solve_schedule(m, {}, p);
    ASSERT_TRUE(a.proven_optimal && b.proven_optimal);
    EXPECT_NEAR(a.objective, b.objective, kTol);
    EXPECT_LE(a.objective, greedy_schedule(m).objective + kTol);
    EXPECT_LE(a.objective, greedy_schedule(m, {}, true).objective + kTol);
  }
}

TEST(MilpScheduler, CostTradesAgainstCycleTime) {
  // Two independent 10 s tasks, both workers able: without costs the split gives c = 10.
  TaskModel m;
  m.workers = {{"human", WorkerKind::human}, {"robot", WorkerKind::robot}};
  m.weights = {0.0, 0.0, 1.0, 0.0};
  for (int i = 0; i < 2; ++i) {
    Task t;
    t.name = "t";
    t.name += std::to_string(i);
    t.options = {TaskOption{10.0, {}}, TaskOption{10.0, {}}};
    m.tasks.push_back(t);
  }
  Schedule s = solve_schedule(m);
  EXPECT_NEAR(s.makespan, 10.0, kTol);
  // The human costs 12 s-equivalent per task: doing both on the robot (c = 20) is cheaper
  // than the split (10 + 12).
  m.weights.economic_cost = 12.0;
  m.tasks[0].options[0]->factors.economic_cost = 1.0;
  m.tasks[1].options[0]->factors.economic_cost = 1.0;
  s = solve_schedule(m);
  EXPECT_NEAR(s.makespan, 20.0, kTol);
  EXPECT_NEAR(s.objective, 20.0, kTol);
  EXPECT_EQ(s.by_worker[1].size(), 2u);
}

TEST(MilpScheduler, InfeasibleWhenEveryWorkerIsForbidden) {
  TaskModel m;
  m.workers = {{"human", WorkerKind::human}, {"robot", WorkerKind::robot}};
  Task t;
  t.name = "screw";
  t.options = {std::nullopt, TaskOption{5.0, {}}};
  m.tasks.push_back(t);
  PlanContext ctx;
  ctx.forbidden = {0, 1};
  EXPECT_EQ(solve_schedule(m, ctx).status, Status::infeasible);
}

}  // namespace
}  // namespace tandem::scheduling
