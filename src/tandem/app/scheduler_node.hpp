#pragma once
/// `tandem node scheduler <cell.yaml>`: the assembly cell's layers 1 and 2 (CellScheduler:
/// Coordinator, OE-DTW, the layer-1 re-plans on a worker lane) as a process of its own, answering
/// the control node's reports (rt/tandem/cell_report → rt/tandem/scheduler_answer) and publishing
/// the schedule in force (rt/tandem/schedule). It plans as the control node does, from the same
/// file and seed (plan_cell_production), and starts a new scheduler per run (method) when a
/// report begins one.
/// Its worker lane is simulated like the in-process run's (the re-plan's answer visible the
/// budget's periods later, the report's period index the lane's clock), in both modes:
///  - lock-step (--lockstep): simulated time, every report answered in turn, so the answers are
///    the in-process ones;
///  - real time: the same, as the reports come. Started (again) while the cell runs, it answers
///    nothing of a run until the cell's state came (CellReport::resync: the cycle, the tasks
///    done, the running ones), which the control node sends when it sees it (back).
/// This loop is not the 1 kHz control loop: it waits for DDS itself.

#include <iosfwd>

#include "tandem/app/node_topics.hpp"
#include "tandem/app/scenario.hpp"

namespace tandem::app {

/// Returns the exit code: 0 the control node ended the runs; 1 no control node within
/// NodeOptions::wait, or it went away (lock-step: or stopped reporting for answer_timeout).
/// ConfigError for a scenario that is not a cell_assembly one.
int run_scheduler_node(const Scenario& s, const NodeOptions& o, std::ostream& log);

}  // namespace tandem::app
