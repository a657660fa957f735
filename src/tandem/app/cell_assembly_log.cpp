#include "tandem/app/cell_assembly_log.hpp"

#include <cmath>

#include "tandem/app/log_channels.hpp"
#include "tandem/app/run_log.hpp"
#include "tandem/app/schedule_command.hpp"
#include "tandem/app/schedule_log.hpp"

namespace tandem::app {

std::uint64_t write_cell_assembly_log(const std::filesystem::path& file, const Scenario& s,
                                      const scheduling::TaskModel& m, const scheduling::Schedule& plan,
                                      const std::string& method, const std::vector<CellCycle>& cycles,
                                      const runtime::Recorder& trace, double d_s) {
  RunLog log;
  log.set_metadata("scenario", s.name);
  log.set_metadata("seed", std::to_string(s.cell.seed));
  log.set_metadata("method", method);
  log.add_channel(log_channel(Topic::safety_plot));
  log.add_channel(log_channel(Topic::schedule));
  log.add_channel(log_channel(Topic::events));
  const std::size_t t = trace.channel("t"), clearance = trace.channel("clearance_m"), rate = trace.channel("path_rate");
  for (std::size_t i = 0; i < trace.rows(); ++i) {
    const double time = trace.at(i, t);
    log.add(Topic::safety_plot, time,  // the cell's truth measures capsules only, and no mode
            safety_plot_message(time, trace.at(i, clearance), NAN, d_s, trace.at(i, rate), NAN));
  }
  if (!cycles.empty()) {
    const double t0 = cycles.front().start;
    log.add(Topic::schedule, t0, {{"t", t0}, {"tasks", schedule_tasks(m, plan_bars(plan), t0)}});
  }
  for (std::size_t k = 0; k < cycles.size(); ++k)
    add_cycle_schedule(log, m, cycles[k].executed, {}, cycles[k].start, /*after_plan=*/k == 0);
  return log.write_mcap(file);
}

}  // namespace tandem::app
