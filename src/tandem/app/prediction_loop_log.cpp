#include "tandem/app/prediction_loop_log.hpp"

#include <cmath>

#include <fmt/format.h>

#include "tandem/app/log_channels.hpp"
#include "tandem/app/run_log.hpp"

namespace tandem::app {

std::uint64_t write_prediction_loop_log(const std::filesystem::path& file, const Scenario& s,
                                        const std::string& config, int person,
                                        const runtime::Recorder& trace,
                                        const std::vector<PredictionEvent>& events, double d_s) {
  RunLog log;
  log.set_metadata("scenario", s.name);
  log.set_metadata("seed", std::to_string(s.cell.seed));
  log.set_metadata("method", config);
  log.set_metadata("person", std::to_string(person));
  log.add_channel(log_channel(Topic::safety_plot));
  log.add_channel(log_channel(Topic::intention));
  log.add_channel(log_channel(Topic::events));
  const std::size_t t = trace.channel("t"), clearance = trace.channel("clearance_m"),
                    mujoco = trace.channel("clearance_mujoco_m"), rate = trace.channel("path_rate");
  for (std::size_t i = 0; i < trace.rows(); ++i) {
    const double time = trace.at(i, t);
    log.add(Topic::safety_plot, time,  // the loop's trace has no safety mode column
            safety_plot_message(time, trace.at(i, clearance), trace.at(i, mujoco), d_s, trace.at(i, rate), NAN));
  }
  for (const PredictionEvent& e : events) {
    const std::string intention = prediction::to_string(e.intention), command = prediction::to_string(e.command);
    log.add(Topic::intention, e.time,
            {{"t", csv_number(e.time)},
             {"decision", intention},
             {"command", command},
             {"pause", e.command == prediction::RobotCommand::pause ? 1.0 : 0.0},
             {"probability", nullptr}});  // Algorithm 2 decides by distance, not by probability
    log.add(Topic::events, e.time,
            event_message(e.time, e.pause_started ? "pause" : "intention",
                          fmt::format("{}: {} (onset {:.2f} s, rms {:.3f} m)", intention, command, e.onset_time, e.rms)));
  }
  return log.write_mcap(file);
}

}  // namespace tandem::app
