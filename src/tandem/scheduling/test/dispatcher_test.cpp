// Layer 2 dispatch rule on a hand-made model where the right answer is known.
#include "tandem/scheduling/dispatcher.hpp"

#include <gtest/gtest.h>

namespace tandem::scheduling {
namespace {

// h0 (human) -> r1 (robot, waits on h0); r2, r3, r4 independent robot tasks of 4, 8, 20 s;
// r3 is in the zone of h0.
TaskModel model() {
  TaskModel m;
  m.workers = {{"op", WorkerKind::human}, {"rob", WorkerKind::robot}};
  auto add = [&](const char* n, int w, double d, std::vector<int> pre, const char* zone) {
    Task t;
    t.name = n;
    t.options.assign(2, std::nullopt);
    t.options[static_cast<std::size_t>(w)] = TaskOption{d, {}};
    t.predecessors = std::move(pre);
    t.zone = zone;
    m.tasks.push_back(t);
  };
  add("h0", 0, 30, {}, "fixture");
  add("r1", 1, 5, {0}, "");
  add("r2", 1, 4, {}, "");
  add("r3", 1, 8, {}, "fixture");
  add("r4", 1, 20, {}, "");
  validate_task_model(m);
  return m;
}

DispatchState state(double predicted_end) {
  DispatchState s;
  s.done.assign(5, 0);
  s.started.assign(5, 0);
  s.started[0] = 1;
  s.robot_queue = {1, 2, 3, 4};
  s.robot = 1;
  s.human_tasks = {0};
  s.human_predicted_end = {predicted_end};
  s.now = 10.0;
  return s;
}

TEST(Dispatcher, TakesTheLongestParallelTaskThatFitsThePredictedWait) {
  const TaskModel m = model();
  const auto reach = m.transitive_predecessors();
  // Wait 25 s: r4 (20 s) fits and is the longest.
  DispatchDecision d = dispatch_robot_task(m, reach, state(35.0));
  EXPECT_EQ(d.task, 4);
  EXPECT_TRUE(d.out_of_order);
  EXPECT_DOUBLE_EQ(d.gap, 25.0);
  // Wait 10 s: r4 does not fit, r3 (8 s) is in the person's zone, so r2 (4 s).
  d = dispatch_robot_task(m, reach, state(20.0));
  EXPECT_EQ(d.task, 2);
  // Wait 3 s: nothing fits, the robot waits.
  EXPECT_EQ(dispatch_robot_task(m, reach, state(13.0)).task, -1);
}

TEST(Dispatcher, FrontOfTheQueueFirstWhenItIsReady) {
  const TaskModel m = model();
  DispatchState s = state(35.0);
  s.done[0] = 1;
  s.human_tasks = {-1};
  const DispatchDecision d = dispatch_robot_task(m, m.transitive_predecessors(), s);
  EXPECT_EQ(d.task, 1);
  EXPECT_FALSE(d.out_of_order);
}

TEST(Dispatcher, ServiceCountsCalls) {
  const TaskModel m = model();
  MilpPlannerService svc;
  PlannerService& layer1 = svc;
  const Schedule s = layer1.plan(m, {});
  EXPECT_TRUE(s.proven_optimal);
  EXPECT_EQ(schedule_violations(m, s), "");
  EXPECT_EQ(svc.calls(), 1);
}

}  // namespace
}  // namespace tandem::scheduling
