#pragma once
/// run.mcap of a cell-assembly run (docs/live-view.md, docs/cell-assembly.md): one production
/// run (layer 1 + 2 when it ran, else the first method), in cell time: /plot/safety from its
/// 50 Hz trace (clearance, D_s, the path rate), /schedule (layer 1's plan of a cycle at the
/// first cycle's start, then every cycle as it ran, schedule_log.hpp) and /events (task starts
/// and ends). After the run, not real-time.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tandem/app/cell_production_stage.hpp"
#include "tandem/app/scenario.hpp"
#include "tandem/runtime/recorder.hpp"
#include "tandem/scheduling/milp_scheduler.hpp"
#include "tandem/scheduling/task_model.hpp"

namespace tandem::app {

/// `trace` has the columns t, clearance_m, path_rate (s, m, [0, 1]). Returns the file's size.
std::uint64_t write_cell_assembly_log(const std::filesystem::path& file, const Scenario& s,
                                      const scheduling::TaskModel& m, const scheduling::Schedule& plan,
                                      const std::string& method, const std::vector<CellCycle>& cycles,
                                      const runtime::Recorder& trace, double d_s);

}  // namespace tandem::app
