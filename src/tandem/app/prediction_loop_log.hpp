#pragma once
/// run.mcap of a prediction closed-loop run (docs/live-view.md): one configuration's first
/// person, named in the metadata record `tandem` (method, person): /plot/safety from its 50 Hz
/// trace (clearance, MuJoCo's distance, D_s, the path rate), and for each Algorithm 2 decision
/// and pause /plot/intention (the intention, the reaction's command, pause 1/0) and /events.
/// After the run, not real-time.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tandem/app/prediction_stage.hpp"
#include "tandem/app/scenario.hpp"
#include "tandem/runtime/recorder.hpp"

namespace tandem::app {

/// `trace` has the columns t, clearance_m, clearance_mujoco_m, path_rate (s, m, m, [0, 1]).
/// Returns the file's size in bytes; std::runtime_error naming the path on failure.
std::uint64_t write_prediction_loop_log(const std::filesystem::path& file, const Scenario& s,
                                        const std::string& config, int person,
                                        const runtime::Recorder& trace,
                                        const std::vector<PredictionEvent>& events, double d_s);

}  // namespace tandem::app
