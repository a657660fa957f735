#pragma once
/// `tandem schedule <tasks.yaml>`: solve layer 1 (docs/scheduling.md), print the plan per
/// worker, write a run folder with the Gantt chart (SVG) and the plan (JSON); optionally
/// simulate production cycles and compare static plan, two-layer and greedy scheduling.

#include <filesystem>
#include <string>
#include <vector>

#include "tandem/scheduling/line_simulation.hpp"

namespace tandem::app {

struct ScheduleOptions {
  std::filesystem::path tasks;
  std::filesystem::path runs_root = "runs";
  bool json = false;
  int simulate_cycles = 0;  ///< > 0: also simulate this many cycles per method
  int seed = 1;
};

/// The layer-1 plan as Gantt bars (one per planned task).
std::vector<scheduling::ExecutedTask> plan_bars(const scheduling::Schedule& s);

/// Gantt chart of timed task bars per worker (one row per worker), SVG text.
std::string render_gantt_svg(const scheduling::TaskModel& m,
                             const std::vector<scheduling::ExecutedTask>& bars,
                             const std::string& title);

/// Runs the command; returns the exit code (0 ok, 1 not proven optimal). Throws ConfigError
/// for an invalid task model before anything is solved or written.
int run_schedule_command(const ScheduleOptions& o);

}  // namespace tandem::app
