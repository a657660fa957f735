// Layer 2 alone (Coordinator), driven step by step on hand-made models where the right answer
// is known: a late person lets the robot take a parallel task, repeated robot failures and a
// person leaving ask layer 1 for a re-plan with the right context.
#include "tandem/scheduling/coordinator.hpp"

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::scheduling {
namespace {

std::size_t z(int i) { return static_cast<std::size_t>(i); }

// One task per entry of `durations` (0: that worker cannot do it).
void add_task(TaskModel& m, const char* name, std::vector<double> durations,
              std::vector<int> pre = {}) {
  Task t;
  t.name = name;
  for (double d : durations)
    t.options.push_back(d > 0 ? std::optional<TaskOption>(TaskOption{d, {}}) : std::nullopt);
  t.predecessors = std::move(pre);
  m.tasks.push_back(t);
}

Schedule plan_of(const TaskModel& m, std::vector<std::vector<int>> lists) {
  Schedule s;
  s.status = Status::ok;
  s.by_worker.resize(z(m.worker_count()));
  for (int w = 0; w < m.worker_count(); ++w)
    for (int i : lists[z(w)]) s.by_worker[z(w)].push_back({i, w, 0.0, 0.0});
  return s;
}

// op does h0 (10 s); the robot's plan is r1 (5 s, after h0), then r2 (15 s, independent).
TaskModel late_person_model() {
  TaskModel m;
  m.workers = {{"op", WorkerKind::human}, {"rob", WorkerKind::robot}};
  add_task(m, "h0", {10, 0});
  add_task(m, "r1", {0, 5}, {0});
  add_task(m, "r2", {0, 15});
  validate_task_model(m);
  return m;
}

// h0's reference: the hand moves 1 m along x in 10 s, sampled at 10 Hz.
std::vector<std::unique_ptr<OeDtw>> straight_line_predictor() {
  std::vector<Vec3> ref;
  std::vector<double> t;
  for (int k = 0; k <= 100; ++k) {
    ref.emplace_back(0.01 * k, 0.0, 0.0);
    t.push_back(0.1 * k);
  }
  std::vector<std::unique_ptr<OeDtw>> p(3);
  p[0] = std::make_unique<OeDtw>(ref, t);
  return p;
}

// The person works at `speed` times the reference pace for 4 s; returns the robot's decision.
Dispatch robot_decision_after_4s(Method method, double speed, double* predicted_end) {
  static const TaskModel m = late_person_model();
  Coordinator c(m, straight_line_predictor());
  c.begin_cycle(plan_of(m, {{0}, {1, 2}}), method);
  const Dispatch h = c.next_dispatch(0, 0.0);
  EXPECT_EQ(h.task, 0);
  c.task_started(0, 0, 0.0);
  // At the start the nominal 10 s wait does not fit r2 (15 s): the robot waits.
  EXPECT_EQ(c.next_dispatch(1, 0.0).task, -1);
  double t = 0.0;
  for (int k = 1; k <= 40; ++k) {
    t = 0.1 * k;
    EXPECT_EQ(c.hand_sample(0, Vec3(0.1 * speed * t, 0.0, 0.0), t), Status::ok);
  }
  *predicted_end = c.running(0).predicted_end;
  return c.next_dispatch(1, t);
}

TEST(Coordinator, LatePersonPerHandSamplesLetsTheRobotTakeAParallelTask) {
  double end = 0.0;
  // Half pace: 40 % of the path after 4 s, so h0 is predicted to end near 20 s; the 16 s wait
  // fits r2, which layer 2 starts ahead of the plan.
  Dispatch d = robot_decision_after_4s(Method::two_layer, 0.5, &end);
  EXPECT_NEAR(end, 20.0, 1.0);
  EXPECT_EQ(d.task, 2);
  EXPECT_TRUE(d.out_of_order);
  // Nominal pace: predicted end near 10 s, 6 s left, r2 does not fit.
  d = robot_decision_after_4s(Method::two_layer, 1.0, &end);
  EXPECT_NEAR(end, 10.0, 1.0);
  EXPECT_EQ(d.task, -1);
  // The static plan ignores the prediction: the robot waits for r1.
  d = robot_decision_after_4s(Method::static_plan, 0.5, &end);
  EXPECT_EQ(d.task, -1);
}

TEST(Coordinator, DecisionsAndEventsDoNotAllocate) {
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  const TaskModel m = late_person_model();
  Coordinator c(m, straight_line_predictor());
  const Schedule plan = plan_of(m, {{0}, {1, 2}});
  c.begin_cycle(plan, Method::two_layer);
  MallocGuard g;
  c.begin_cycle(plan, Method::two_layer);
  c.task_started(0, c.next_dispatch(0, 0.0).task, 0.0);
  for (int k = 1; k <= 40; ++k) c.hand_sample(0, Vec3(0.005 * k, 0.0, 0.0), 0.1 * k);
  const Dispatch d = c.next_dispatch(1, 4.0);
  c.task_started(1, d.task, 4.0);
  c.task_failed(1, 19.0);
  c.task_finished(0, 20.0);
  c.replan_context(20.0);
  EXPECT_EQ(g.count(), 0);
  EXPECT_EQ(d.task, 2);
}

// r0: robot 5 s or person 8 s, planned for the robot.
TaskModel shared_task_model(bool person_can) {
  TaskModel m;
  m.workers = {{"op", WorkerKind::human}, {"rob", WorkerKind::robot}};
  add_task(m, "r0", {person_can ? 8.0 : 0.0, 5});
  add_task(m, "r1", {0, 4}, {0});
  validate_task_model(m);
  return m;
}

// Number of failures of r0 after which a re-plan was first requested (0: never, in 4).
int failures_until_replan(Method method, bool person_can, int max_failures) {
  const TaskModel m = shared_task_model(person_can);
  Coordinator c(m, {}, {Method::two_layer, max_failures});
  c.begin_cycle(plan_of(m, {{}, {0, 1}}), method);
  double t = 0.0;
  for (int k = 1; k <= 4; ++k) {
    const Dispatch d = c.next_dispatch(1, t);
    EXPECT_EQ(d.task, 0);  // the failed task is back at the front of the robot's queue
    c.task_started(1, 0, t);
    t += 5.0;
    c.task_failed(1, t);
    EXPECT_FALSE(c.started(0));
    if (c.replan_requested()) {
      const PlanContext& ctx = c.replan_context(t);
      EXPECT_EQ(ctx.forbidden[z(0 * 2 + 1)], 1);  // r0 no longer on this robot
      EXPECT_EQ(ctx.forbidden[z(0 * 2 + 0)], 0);
      EXPECT_EQ(ctx.pending[0], 1);
      EXPECT_EQ(ctx.pending[1], 1);
      EXPECT_DOUBLE_EQ(ctx.now, t);
      EXPECT_FALSE(c.replan_requested());
      return k;
    }
  }
  return 0;
}

TEST(Coordinator, RepeatedRobotFailuresRequestAReplan) {
  EXPECT_EQ(failures_until_replan(Method::two_layer, true, 2), 2);
  EXPECT_EQ(failures_until_replan(Method::two_layer, true, 3), 3);
  EXPECT_EQ(failures_until_replan(Method::two_layer, true, 1), 1);
  // Nobody else may do r0: re-planning would not help.
  EXPECT_EQ(failures_until_replan(Method::two_layer, false, 2), 0);
  // The static plan never re-plans by itself.
  EXPECT_EQ(failures_until_replan(Method::static_plan, true, 2), 0);
}

TEST(Coordinator, OutOfPlanTaskRequestsAReplanAndLeavesTheRobotQueue) {
  const TaskModel m = shared_task_model(true);
  Coordinator c(m, {});
  c.begin_cycle(plan_of(m, {{}, {0, 1}}), Method::two_layer);
  EXPECT_EQ(c.next_dispatch(0, 0.0).task, -1);  // nothing planned for the person
  EXPECT_EQ(c.out_of_plan_candidate(0), 0);
  c.out_of_plan(0, 0, 0.0);
  EXPECT_TRUE(c.replan_requested());
  EXPECT_EQ(c.queue(1), std::vector<int>{1});
  // r1 waits on the person's r0: released at its expected end (start + nominal 8 s).
  const PlanContext& ctx = c.replan_context(1.0);
  EXPECT_EQ(ctx.pending[0], 0);
  EXPECT_DOUBLE_EQ(ctx.task_release[1], 8.0);
  EXPECT_DOUBLE_EQ(ctx.worker_ready[0], 8.0);
  EXPECT_DOUBLE_EQ(ctx.worker_ready[1], 1.0);
}

TEST(Coordinator, APlanThatArrivesLateLeavesOutTheTasksStartedMeanwhile) {
  // Live, layer 1 plans on a worker lane while the line goes on: r0 starts on the robot after
  // the context was taken; the answer still lists it and must not block the robot's queue.
  const TaskModel m = shared_task_model(true);
  Coordinator c(m, {});
  const Schedule plan = plan_of(m, {{}, {0, 1}});
  c.begin_cycle(plan, Method::two_layer);
  const PlanContext ctx = c.replan_context(0.0);
  EXPECT_EQ(ctx.pending, (std::vector<char>{1, 1}));
  c.task_started(1, 0, 0.0);
  ASSERT_TRUE(c.apply_plan(plan));
  EXPECT_EQ(c.queue(1), std::vector<int>{1});
  c.task_finished(1, 5.0);
  EXPECT_EQ(c.next_dispatch(1, 5.0).task, 1);
}

TEST(Coordinator, PersonLeavingMidTaskRequestsAReplanWithoutThem) {
  TaskModel m;
  m.workers = {{"ann", WorkerKind::human}, {"bob", WorkerKind::human}, {"rob", WorkerKind::robot}};
  add_task(m, "a", {10, 12, 0});
  add_task(m, "b", {5, 5, 6}, {0});
  add_task(m, "c", {0, 0, 3});
  validate_task_model(m);
  Coordinator c(m, {});
  c.begin_cycle(plan_of(m, {{0, 1}, {}, {2}}), Method::two_layer);
  c.task_started(0, c.next_dispatch(0, 0.0).task, 0.0);
  c.task_started(2, c.next_dispatch(2, 0.0).task, 0.0);
  c.person_left(0, 3.0);
  EXPECT_TRUE(c.replan_requested());
  EXPECT_FALSE(c.started(0));  // ann's running task is to be done again
  EXPECT_EQ(c.next_dispatch(0, 3.0).task, -1);
  const PlanContext& ctx = c.replan_context(3.0);
  EXPECT_EQ(ctx.pending, (std::vector<char>{1, 1, 0}));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(ctx.forbidden[z(i * 3 + 0)], 1) << "task " << i;  // nothing for ann
    EXPECT_EQ(ctx.forbidden[z(i * 3 + 1)], 0) << "task " << i;
    EXPECT_EQ(ctx.forbidden[z(i * 3 + 2)], 0) << "task " << i;
  }
  EXPECT_DOUBLE_EQ(ctx.worker_ready[2], 3.0);  // the robot's c: 0 + 3 s
  // Layer 1 (here the list scheduler) gives a to bob; the coordinator dispatches it.
  const Schedule s = greedy_schedule(m, ctx);
  ASSERT_TRUE(s.feasible());
  EXPECT_EQ(s.worker_of[0], 1);
  EXPECT_NE(s.worker_of[1], 0);
  ASSERT_TRUE(c.apply_plan(s));
  EXPECT_EQ(c.next_dispatch(1, 3.0).task, 0);
  EXPECT_EQ(c.next_dispatch(0, 3.0).task, -1);
}

TEST(Coordinator, GreedyLeavesATaskToAWorkerThatFinishesItSooner) {
  // t0: person 10 s or robot 4 s; the robot is busy with t1 until 3 s.
  TaskModel m;
  m.workers = {{"op", WorkerKind::human}, {"rob", WorkerKind::robot}};
  add_task(m, "t0", {10, 4});
  add_task(m, "t1", {0, 3});
  validate_task_model(m);
  Coordinator c(m, {});
  c.begin_cycle(Schedule{}, Method::greedy);
  // Longest tail + duration first: t0 (4 s) before t1 (3 s); the robot is idle, so it gets t0.
  EXPECT_EQ(c.next_dispatch(0, 0.0).task, -1);
  EXPECT_EQ(c.next_dispatch(1, 0.0).task, 0);
  c.task_started(1, 1, 0.0);  // the robot does t1 instead: it ends t0 at 7 s, the person at 10 s
  EXPECT_EQ(c.next_dispatch(0, 0.0).task, -1);
  EXPECT_EQ(c.next_dispatch(0, 5.0).task,
            -1);  // at 5 s: the person would end at 15 s, the robot at 9 s
  c.task_finished(1, 3.0);
  c.task_started(1, 0, 3.0);  // t0 on the robot: nothing left for the person
  EXPECT_EQ(c.next_dispatch(0, 3.0).task, -1);
  EXPECT_EQ(c.tasks_left(), 1);
}

}  // namespace
}  // namespace tandem::scheduling
