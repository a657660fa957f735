#pragma once
/// Layer 2 of the two-layer scheduler (thesis sec. 7.3.2) and the layer-1 service interface.
///
/// Layer 1 (PlannerService) computes the full assignment and sequence; the thesis deploys it
/// as a ROS server node. Layer 2 (dispatch_robot_task) is its client: when the robot's next
/// planned task waits on a person, it picks a parallel task that fits the predicted wait, and
/// it decides when a full re-plan from layer 1 is needed. Here both run in one process; a
/// transport (e.g. DDS request/reply) implements PlannerService to put layer 1 elsewhere.

#include <vector>

#include "tandem/scheduling/milp_scheduler.hpp"

namespace tandem::scheduling {

/// Layer 1 as a service: "plan the pending tasks of this model in this context".
class PlannerService {
 public:
  virtual ~PlannerService() = default;
  virtual Schedule plan(const TaskModel& m, const PlanContext& ctx) = 0;
};

/// The in-process layer-1 service: the CBC MILP.
class MilpPlannerService final : public PlannerService {
 public:
  explicit MilpPlannerService(const MilpParams& p = {}) : p_(p) {}
  Schedule plan(const TaskModel& m, const PlanContext& ctx) override;
  int calls() const noexcept { return calls_; }

 private:
  MilpParams p_;
  int calls_ = 0;
};

/// What layer 2 sees when a robot is free.
struct DispatchState {
  std::vector<char> done;        ///< per task
  std::vector<char> started;     ///< per task: running or done
  std::vector<int> robot_queue;  ///< the robot's planned tasks not started, in plan order
  int robot = -1;                ///< worker index of the robot
  /// The task each person is doing now (-1 idle), with its predicted end (s) from OE-DTW.
  std::vector<int> human_tasks;
  std::vector<double> human_predicted_end;
  double now = 0.0;  ///< s
};

struct DispatchDecision {
  int task = -1;              ///< task to start now on the robot, -1 = wait
  bool out_of_order = false;  ///< not the queue's front: a layer-2 dispatch
  double gap = 0.0;           ///< predicted wait the task had to fit in, s
};

/// Layer 2 rule: start the queue's front if its predecessors are done. Otherwise the front
/// waits for people; its earliest start is predicted as the latest predicted end among the
/// running human tasks it (transitively) depends on, or the latest predicted end of all
/// running human tasks if it waits on tasks not started yet. A later queued task is dispatched
/// when its predecessors are done, it is not in the zone of a running human task, and its
/// duration fits the predicted wait; the longest such task is taken (ties: earlier in plan).
/// `reach` is TaskModel::transitive_predecessors().
DispatchDecision dispatch_robot_task(const TaskModel& m,
                                     const std::vector<std::vector<char>>& reach,
                                     const DispatchState& s);

}  // namespace tandem::scheduling
