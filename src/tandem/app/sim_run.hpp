#pragma once
/// Runs a wired SimRig with the app's progress bar (on stderr, terminals only): the one step
/// loop of every simulated scenario.

#include <functional>
#include <string>

#include "tandem/runtime/sim_rig.hpp"

namespace tandem::app {

/// Starts the rig at q0 and steps it: at most max_steps physics steps, or until done() (checked
/// before each step) says so. expected_time (s) scales the bar. pace > 0: paced to the wall
/// clock (SimRunLimits::pace), wake-up lateness into `lateness` if not null.
runtime::SimRunStats run_with_progress(runtime::SimRig& rig, const JointVec& q0, const std::string& label,
                                       bool progress, double expected_time, long max_steps,
                                       std::function<bool()> done = {}, long progress_every = 200,
                                       double pace = 0.0, runtime::JitterHistogram* lateness = nullptr);

}  // namespace tandem::app
