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

#include "tandem/app/scenario_runner.hpp"

namespace tandem::app {

RunResult run_cell_assembly(const Scenario& s, const RunOptions& o);

}  // namespace tandem::app
