#pragma once
/// Layer 2 of the two-layer scheduler (thesis ch. 7.3.2), as an object a caller drives step by
/// step with its own clock: it keeps the plan in force (one queue of tasks per worker), the
/// state of every task and worker, and an OE-DTW predictor per task a person can do.
///
/// Inputs (each with the current time `now`, s, never decreasing):
///   task_started, task_finished, task_failed: what a worker did;
///   out_of_plan: a person started a task planned for someone else;
///   person_left: a person left the line (the running task is pending again);
///   hand_sample: a hand tracker sample of a person's running task (OE-DTW input).
/// Outputs:
///   next_dispatch(w): for an idle worker, the task it should start now (or none);
///   running(w).predicted_end, expected_end(w): OE-DTW's predicted end of a running human task;
///   replan_requested(), replan_context(): the PlanContext for layer 1, whose answer goes back
///   through apply_plan().
/// Layer 1 is not called here: LineSimulation calls it synchronously; a live caller runs it on
/// a worker lane, e.g. replan_schedule(m, replan_context(now), plan_in_force, {budget})
/// (replan.hpp, returns within a wall-time budget), keeps dispatching from the plan in force
/// meanwhile, and calls apply_plan() with the answer (tasks that started in between are left out
/// of the new queues; a new request made meanwhile, replan_requested(), is served next).
/// LineSimulation keeps the MILP service with a node limit, not a wall-time budget, so that its
/// runs stay reproducible per seed.
///
/// Methods (as in LineSimulation): static_plan follows the plan and never re-plans by itself;
/// two_layer uses OE-DTW's predictions, dispatches parallel robot tasks (dispatch_robot_task)
/// and requests re-plans; greedy has no plan (a free worker takes the ready task with the
/// longest tail if nobody else would finish it sooner).
///
/// After construction and begin_cycle(), no call allocates (the state is sized to the model);
/// replan_context() and apply_plan() copy into preallocated vectors too, but layer 1 itself
/// allocates.

#include <memory>
#include <vector>

#include "tandem/scheduling/dispatcher.hpp"
#include "tandem/scheduling/oe_dtw.hpp"

namespace tandem::scheduling {

enum class Method { static_plan, two_layer, greedy };
const char* to_string(Method m) noexcept;

struct CoordinatorParams {
  Method method = Method::two_layer;
  int max_robot_failures = 2;  ///< failures of one task on one robot before layer 1 re-plans it
};

/// A worker's running task as the coordinator knows it.
struct RunningTask {
  int task = -1;               ///< -1: idle
  double start = 0.0;          ///< s
  double nominal = 0.0;        ///< t_iw of the model, s
  double predicted_end = 0.0;  ///< s: start + nominal, then OE-DTW's estimate (humans)
};

/// What an idle worker should start now.
struct Dispatch {
  int task = -1;              ///< -1: wait
  bool out_of_order = false;  ///< a layer-2 dispatch ahead of the plan
};

class Coordinator {
 public:
  /// `predictors[i]`: OE-DTW with the reference execution of task i (nullptr: none, the nominal
  /// duration is the prediction); empty: none at all. Throws ConfigError on a bad size.
  Coordinator(const TaskModel& m, std::vector<std::unique_ptr<OeDtw>> predictors,
              const CoordinatorParams& p = {});

  /// A new cycle: every task pending, every worker idle and present, queues from `plan`
  /// (ignored by greedy; must have one list per worker otherwise).
  void begin_cycle(const Schedule& plan, Method method, double now = 0.0);
  void begin_cycle(const Schedule& plan, double now = 0.0) { begin_cycle(plan, p_.method, now); }

  // --- inputs -----------------------------------------------------------------------------
  /// Worker `w` started task `i` (dispatched or not): `i` leaves every queue.
  void task_started(int w, int i, double now);
  /// The running task of `w` ended successfully.
  void task_finished(int w, double now);
  /// The running task of robot `w` failed: it goes back to the front of w's queue. In two_layer,
  /// after max_robot_failures failures of the task, when another worker may do it and this one
  /// was not yet forbidden it, `w` is forbidden the task and a re-plan is requested.
  void task_failed(int w, double now);
  /// A person started task `i` although the plan gave it to someone else (task_started() plus,
  /// in two_layer, a re-plan request).
  void out_of_plan(int w, int i, double now);
  /// Person `w` left: the running task (if any) becomes pending again, `w` is forbidden every
  /// task and gets no more dispatches, and a re-plan is requested (every method but greedy,
  /// which has no plan). Layer 1 finds no plan if nobody else can do one of the tasks.
  void person_left(int w, double now);
  /// Hand tracker sample (m) of person `w`'s running task: OE-DTW moves its predicted end.
  /// invalid_input when `w` runs nothing, the task has no predictor or the sample is not finite.
  Status hand_sample(int w, const Vec3& hand, double now) noexcept;

  // --- outputs ----------------------------------------------------------------------------
  /// For idle, present worker `w`: the task to start now, per method (the queue's front when
  /// ready; two_layer robots: dispatch_robot_task; greedy: the list rule). The caller reports
  /// the start with task_started(). People are not dispatched ahead of their plan.
  Dispatch next_dispatch(int w, double now);
  /// For an idle person `w`: the first ready task planned for a robot that `w` can do (robots
  /// in worker order, each queue in plan order), -1 none; what a person would take out of plan.
  int out_of_plan_candidate(int w) const noexcept;
  /// When worker `w` is expected to be free, s: now if idle; otherwise the predicted end
  /// (two_layer, people: OE-DTW's), else start + nominal; never before now.
  double expected_end(int w, double now) const noexcept;
  bool replan_requested() const noexcept { return replan_; }
  /// The context layer 1 plans in: tasks not started are pending, released at the expected end
  /// of the running tasks they depend on; workers ready at their expected end; the forbidden
  /// assignments. Clears the request. Valid until the next call.
  const PlanContext& replan_context(double now);
  /// Layer 1's answer: each worker's queue becomes its list in `s` without the tasks started
  /// since (counted as a re-plan either way). False, queues unchanged, when `s` is infeasible or
  /// has not one list per worker.
  bool apply_plan(const Schedule& s);

  // --- state ------------------------------------------------------------------------------
  const RunningTask& running(int w) const noexcept { return run_[idx(w)]; }
  bool done(int i) const noexcept { return done_[idx(i)] != 0; }
  bool started(int i) const noexcept { return started_[idx(i)] != 0; }
  /// Predecessors done, not started.
  bool ready(int i) const noexcept;
  bool has_predictor(int i) const noexcept { return predictors_[idx(i)] != nullptr; }
  bool present(int w) const noexcept { return present_[idx(w)] != 0; }
  int tasks_left() const noexcept { return left_; }
  /// apply_plan() calls since begin_cycle().
  int replans() const noexcept { return replans_; }
  const std::vector<int>& queue(int w) const noexcept { return queue_[idx(w)]; }
  Method method() const noexcept { return method_; }
  bool is_human(int w) const noexcept { return m_.workers[idx(w)].kind == WorkerKind::human; }

 private:
  static std::size_t idx(int i) noexcept { return static_cast<std::size_t>(i); }
  void remove_from_queues(int i) noexcept;
  void set_queues(const Schedule& s) noexcept;
  Dispatch decide_greedy(int w, double now);

  const TaskModel& m_;
  CoordinatorParams p_;
  int n_ = 0, nw_ = 0;
  std::vector<std::unique_ptr<OeDtw>> predictors_;  // per task
  std::vector<std::vector<char>> reach_;            // transitive predecessors
  std::vector<double> tail_, dmin_;                 // greedy's priority: tail + least duration
  std::vector<int> humans_, robots_;
  Method method_ = Method::two_layer;
  // State of the cycle.
  std::vector<RunningTask> run_;         // per worker
  std::vector<char> done_, started_;     // per task
  std::vector<char> forbidden_;          // [task * workers + worker]
  std::vector<char> present_;            // per worker
  std::vector<int> failures_;            // per task
  std::vector<std::vector<int>> queue_;  // per worker, capacity n
  bool replan_ = false;
  int left_ = 0, replans_ = 0;
  // Scratch, sized at construction.
  PlanContext ctx_;
  DispatchState ds_;
  std::vector<int> cand_;
  OeDtwEstimate est_;
};

}  // namespace tandem::scheduling
