#pragma once
/// `/schedule` and `/events` of executed scheduling cycles for run.mcap (docs/live-view.md): at
/// each task's start and end, and every `estimate_period` while OE-DTW updates a person's
/// running task, the schedule as it stands: the tasks finished so far with their times, the
/// running ones with `end` = start + the model's duration and, when OE-DTW estimated it,
/// `predicted_end`. The true end of a running task is not shown (the viewer sees what the
/// coordinator knew). Used by the scheduling runner (simulated cycle 1) and the cell-assembly
/// runner (every production cycle, in cell time).

#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/app/run_log.hpp"
#include "tandem/scheduling/line_simulation.hpp"
#include "tandem/scheduling/task_model.hpp"

namespace tandem::app {

/// {"id", "worker", "start", "end"} of timed tasks (s), shifted by `offset` (s).
nlohmann::json schedule_tasks(const scheduling::TaskModel& m, const std::vector<scheduling::ExecutedTask>& tasks,
                              double offset = 0.0);

/// The cycle's schedule at `now` (s, the cycle's own time), times shifted by `offset` (s).
nlohmann::json schedule_at(const scheduling::TaskModel& m, const std::vector<scheduling::ExecutedTask>& executed,
                           const std::vector<scheduling::EndEstimate>& estimates, double now, double offset = 0.0);

/// Adds one cycle's /schedule messages and its task_start / task_end /events to `log` (which
/// must have both channels), in the cycle's time + `offset`. `after_plan`: a plan message stands
/// at the cycle's start (no as-run message there, so a viewer shows the plan until the first
/// change).
void add_cycle_schedule(RunLog& log, const scheduling::TaskModel& m,
                        const std::vector<scheduling::ExecutedTask>& executed,
                        const std::vector<scheduling::EndEstimate>& estimates, double offset = 0.0,
                        bool after_plan = false, double estimate_period = 0.5);

}  // namespace tandem::app
