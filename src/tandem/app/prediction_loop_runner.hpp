#pragma once
/// Runs a `type: prediction_loop` scenario (prediction_loop_scenario.hpp): every configuration
/// on the same live people, the ground truth against what the safety layer and the prediction
/// stage did, the checks, and the run folder (runs.csv, reaches.csv, traces, plots).

#include "tandem/app/scenario_runner.hpp"

namespace tandem::app {

RunResult run_prediction_loop(const Scenario& s, const RunOptions& o);

}  // namespace tandem::app
