// Schedule helpers: the validity check, serial schedule generation, list scheduling.
#include "tandem/scheduling/schedule.hpp"

#include <gtest/gtest.h>

#include "random_model.hpp"
#include "tandem/scheduling/milp_scheduler.hpp"

namespace tandem::scheduling {
namespace {

using testing::random_model;

TEST(ScheduleViolations, DetectsOverlapPrecedenceAndDuration) {
  std::mt19937 rng(3);
  const TaskModel m = random_model(rng, 6, 2, 0.4);
  const Schedule good = solve_schedule(m);
  ASSERT_EQ(schedule_violations(m, good), "");
  // Shift the first task of the busiest worker into its successor on that worker.
  Schedule bad = good;
  auto& list = bad.by_worker[bad.by_worker[0].size() >= 2 ? 0 : 1];
  ASSERT_GE(list.size(), 2u);
  list[1].start = list[0].start;
  list[1].end = list[1].start + m.duration(list[1].task, list[1].worker);
  bad.start_of[static_cast<std::size_t>(list[1].task)] = list[1].start;
  bad.end_of[static_cast<std::size_t>(list[1].task)] = list[1].end;
  EXPECT_NE(schedule_violations(m, bad), "");
  Schedule wrong_d = good;
  wrong_d.end_of[0] += 1.0;
  EXPECT_NE(schedule_violations(m, wrong_d), "");
}

TEST(GreedySchedule, ValidOnRandomInstancesAndBoundedBelowByTheOptimum) {
  std::mt19937 rng(11);
  for (int k = 0; k < 30; ++k) {
    const TaskModel m = random_model(rng, 3 + k % 6, 2 + k % 2, 0.3);
    for (bool cost_aware : {false, true}) {
      const Schedule g = greedy_schedule(m, {}, cost_aware);
      EXPECT_EQ(schedule_violations(m, g), "") << k;
      EXPECT_GE(g.objective, testing::brute_force_optimum(m) - 1e-9) << k;
    }
  }
}

TEST(BuildSchedule, LeftShiftsAndHonoursReleaseAndReadyTimes) {
  // a (3 s) -> b (2 s) on one worker; release of a at 5, worker ready at 6.
  TaskModel m;
  m.workers = {{"h", WorkerKind::human}};
  Task a;
  a.name = "a";
  a.options = {TaskOption{3.0, {}}};
  Task b = a;
  b.name = "b";
  b.options = {TaskOption{2.0, {}}};
  b.predecessors = {0};
  m.tasks = {a, b};
  PlanContext ctx;
  ctx.task_release = {5.0, 0.0};
  ctx.worker_ready = {6.0};
  const Schedule s = build_schedule(m, {0, 1}, {0, 0}, ctx);
  EXPECT_DOUBLE_EQ(s.start_of[0], 6.0);
  EXPECT_DOUBLE_EQ(s.start_of[1], 9.0);
  EXPECT_DOUBLE_EQ(s.makespan, 11.0);
  EXPECT_EQ(schedule_violations(m, s, ctx), "");
  const auto tail = tail_lengths(m);
  EXPECT_DOUBLE_EQ(tail[0], 2.0);
  EXPECT_DOUBLE_EQ(tail[1], 0.0);
  // Heads: a waits for the worker (6 > its release 5); b for a's shortest duration after that.
  const auto head = head_lengths(m, ctx);
  EXPECT_DOUBLE_EQ(head[0], 6.0);
  EXPECT_DOUBLE_EQ(head[1], 9.0);
}

}  // namespace
}  // namespace tandem::scheduling
