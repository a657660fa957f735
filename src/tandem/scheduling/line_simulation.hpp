#pragma once
/// Discrete-event simulation of production cycles on a collaborative line, to compare
/// schedulers under what real people and robots do (DESIGN sec. 8, "workers on a line"):
/// human task durations that vary around the nominal value (a per-cycle pace and a per-task
/// log-normal factor), pauses, tasks a person does out of plan, robot failures (an attempt that
/// takes the full time and must be repeated), and workspace zones.
///
/// Methods compared on the same random draws per cycle (common random numbers):
///   static_plan  the layer-1 plan, each worker doing its list in order, no reaction;
///   two_layer    layer 1 + layer 2: OE-DTW predicts the running human tasks from a 10 Hz hand
///                trajectory, layer 2 dispatches parallel robot tasks, layer 1 re-plans when a
///                person does a robot task or a robot fails a task max_robot_failures times;
///   greedy       an online list scheduler without a plan: a free worker takes the ready task
///                with the longest tail if nobody else would finish it sooner.
/// The decisions of all three are a Coordinator's (coordinator.hpp), driven here by the events
/// of the simulated cycle; the simulation keeps what the people and robots really do (true
/// durations, pauses, failures, hand paths, the choice to take a task out of plan) and calls
/// layer 1 synchronously when the coordinator requests a re-plan.
///
/// Simulated time only (no clocks); everything is seeded.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "tandem/scheduling/coordinator.hpp"

namespace tandem::scheduling {

struct LineSimParams {
  double human_sigma = 0.25;                ///< log-normal sigma of a task's duration factor
  double human_pace_sigma = 0.15;           ///< log-normal sigma of the operator's pace per cycle
  double pause_probability = 0.1;           ///< per human task
  double pause_min = 5.0;                   ///< s
  double pause_max = 20.0;                  ///< s
  double robot_failure_probability = 0.08;  ///< per attempt
  int max_robot_failures = 2;               ///< failures of one task before layer 1 re-plans it
  double out_of_plan_probability = 0.3;     ///< an idle person takes a ready robot task
  double sample_period = 0.1;               ///< hand tracker period (OE-DTW input), s
  double tracker_noise = 0.005;             ///< m, per axis
  /// Pace that varies within a task: the hand path is cut into `pace_segments` stretches of
  /// equal path parameter, each done at its own log-normal speed (sigma `within_task_sigma`),
  /// rescaled so the task's working time is unchanged (the per-task factor above). 0: the whole
  /// task is a uniform time-scaling of the reference, the case OE-DTW's rate estimate is exact for.
  double within_task_sigma = 0.0;
  int pace_segments = 5;
  template <class V>
  void visit(V& v) {
    v("human_sigma", human_sigma, Range::closed(0.0, 1.0));
    v("human_pace_sigma", human_pace_sigma, Range::closed(0.0, 1.0));
    v("pause_probability", pause_probability, Range::closed(0.0, 1.0));
    v("pause_min", pause_min, Range::non_negative(), "s");
    v("pause_max", pause_max, Range::non_negative(), "s");
    v("robot_failure_probability", robot_failure_probability, Range::closed(0.0, 0.9));
    v("max_robot_failures", max_robot_failures, Range::closed(1, 100));
    v("out_of_plan_probability", out_of_plan_probability, Range::closed(0.0, 1.0));
    v("sample_period", sample_period, Range::open_closed(0.0, 1.0), "s");
    v("tracker_noise", tracker_noise, Range::non_negative(), "m");
    v("within_task_sigma", within_task_sigma, Range::closed(0.0, 1.5));
    v("pace_segments", pace_segments, Range::closed(1, 100));
  }
};

/// One task execution (a failed robot attempt is listed too).
struct ExecutedTask {
  int task = -1;
  int worker = -1;
  double start = 0.0;
  double end = 0.0;
  bool failed = false;        ///< robot attempt that failed
  bool out_of_order = false;  ///< dispatched by layer 2 ahead of the plan
  bool out_of_plan = false;   ///< a person did a task planned for a robot
};

/// One OE-DTW estimate of a running human task's end, at a tracker tick (two_layer).
struct EndEstimate {
  double t = 0.0;              ///< s since the cycle's start
  int task = -1;
  int worker = -1;
  double start = 0.0;          ///< s, when the task started
  double nominal_end = 0.0;    ///< s, start + the model's duration
  double predicted_end = 0.0;  ///< s, OE-DTW's estimate
};

struct CycleMetrics {
  double cycle_time = 0.0;  ///< s
  double robot_idle = 0.0;  ///< sum over robots of (cycle time - busy time), s
  double human_idle = 0.0;  ///< sum over people of (cycle time - busy time), s
  int replans = 0;
  int dispatches = 0;  ///< layer-2 out-of-order dispatches
  int robot_failures = 0;
  int out_of_plan = 0;
  /// Error of the predicted end of running human tasks, sampled at 20-80 % of each task:
  /// OE-DTW (sum, count) and the nominal-duration baseline (sum).
  double prediction_abs_error_sum = 0.0;
  double nominal_abs_error_sum = 0.0;
  int prediction_samples = 0;
  bool completed = false;
  std::vector<ExecutedTask> executed;
  std::vector<EndEstimate> end_estimates;  ///< every tracker tick's estimate, in time order
};

class LineSimulation;

/// Per-cycle means of one method over a run of cycles (compare_methods()).
struct MethodSummary {
  Method method = Method::static_plan;
  double cycle_time = 0.0, robot_idle = 0.0, human_idle = 0.0;  ///< s, means per cycle
  double replans = 0.0, dispatches = 0.0;                        ///< means per cycle
  int incomplete = 0;                                            ///< cycles that did not complete
  double oe_dtw_end_error = 0.0;   ///< s, mean over the sampled predictions (two_layer)
  double nominal_end_error = 0.0;  ///< s, the nominal-duration baseline on the same samples
  std::vector<CycleMetrics> cycles;  ///< every cycle, in order
};

/// Runs `cycles` cycles of static_plan, two_layer and greedy (in that order), cycle c with seed
/// first_seed + c for every method. `progress(done, total)` is called after each cycle run.
std::vector<MethodSummary> compare_methods(LineSimulation& sim, int cycles, std::uint64_t first_seed,
                                           const std::function<void(int, int)>& progress = {});

class LineSimulation {
 public:
  /// `plan` is the layer-1 plan of the whole cycle (used by static_plan and two_layer).
  /// `layer1` serves re-plans. Throws ConfigError on bad parameters.
  LineSimulation(const TaskModel& m, Schedule plan, PlannerService& layer1,
                 const LineSimParams& p = {});
  ~LineSimulation();
  LineSimulation(const LineSimulation&) = delete;
  LineSimulation& operator=(const LineSimulation&) = delete;

  /// Simulates one cycle; the same seed gives the same people and failures for every method.
  CycleMetrics run_cycle(Method method, std::uint64_t seed);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::scheduling
