#pragma once
/// Runs a `type: cell_assembly` scenario (cell_assembly_scenario.hpp, docs/cell-assembly.md):
///  1. teaching: the walk-through scenario (the simulated operator guides the robot, the path
///     is recorded and played back);
///  2. correction: the coaching scenario with the taught path as its demonstration (one pose
///     DMP), corrected once by the operator (eq. 4.27-4.30), the tank's books checked;
///  3. production: per method (static plan; layer 1 + 2 live) `cycles` cycles of the task model
///     beside a live person on the same seed: the robot on its pick-and-place path under the CBF
///     safety layer and the prediction stage's reaction policy, layer 2 in the loop
///     (cell_production_stage.hpp), layer-1 re-plans on the worker lane within their budget;
///  4. the run folder: summary.json, report.html (paths, Gantt charts as planned and as run,
///     clearance, reactions, tank energy), cycles.csv, tasks.csv, replans.csv, traces.

#include <memory>
#include <vector>

#include "tandem/app/scenario_runner.hpp"
#include "tandem/scheduling/oe_dtw.hpp"
#include "tandem/scheduling/schedule.hpp"
#include "tandem/scheduling/task_model.hpp"

namespace tandem::app {

/// What production plans with, the same in every process that runs a part of it (the control
/// node and the scheduler node compute it from the same file and seed): the task model with the
/// person's nominal durations from a reference execution of each task (a reference person,
/// seed 1000 + cell.seed, the robot at rest), layer 1's plan of a cycle (node-limited: the same
/// on any machine), and each task's reference hand (OE-DTW's reference).
struct CellProductionPlan {
  scheduling::TaskModel model;
  scheduling::Schedule plan;
  std::vector<std::vector<Vec3>> hand;      ///< per task, every sample_period
  std::vector<std::vector<double>> times;   ///< s from the task's start
  int human = 0;                            ///< the person's worker index
  double period = 0.001;                    ///< s, the control period
  int latency = 1;                          ///< periods the re-plan lane takes (budget / period)
  /// A new OE-DTW per task with a reference (nullptr for the others).
  std::vector<std::unique_ptr<scheduling::OeDtw>> predictors() const;
};
/// ConfigError when layer 1 finds no plan.
CellProductionPlan plan_cell_production(const Scenario& s);
/// The seed of a method's out-of-plan draws.
std::uint64_t cell_scheduler_seed(const Scenario& s);

RunResult run_cell_assembly(const Scenario& s, const RunOptions& o);

}  // namespace tandem::app
