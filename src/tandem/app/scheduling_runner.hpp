#pragma once
/// Runs a scheduling scenario (type: scheduling): layer 1 solves the task model, then
/// `cycles` production cycles are simulated for the static plan, layer 1 + layer 2 and the
/// greedy list scheduler on the same random draws (docs/scheduling.md). Writes the run folder:
/// config.yaml, cycles.csv (every cycle of every method), summary.json, gantt.svg (the plan),
/// gantt-two-layer-cycle1.svg, idle.svg (robot idle per cycle), report.html.

#include "tandem/app/scenario_runner.hpp"

namespace tandem::app {

RunResult run_scheduling(const Scenario& s, const RunOptions& o);

}  // namespace tandem::app
