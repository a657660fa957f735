#pragma once
/// `tandem node tracking <scenario>`: the safety scenario's person, cameras, skeleton fusion and
/// body capsules (SafetyPersonStage + SafetyTrackingStage, the in-process run's stages) as a
/// process of its own, publishing the fused skeleton and the capsules (tandem_msgs,
/// rt/tandem/skeleton_fused, rt/tandem/body_capsules, and rt/tandem/body_capsules_true_radii
/// for SSM) stamped with the cell clock. It has no clock of its own:
///  - real-time mode: it follows the control node's rt/clock (the newest), computing the person
///    at each new clock time; started late or restarted, it picks up at the cell's time;
///  - lock-step (--lockstep): it answers every rt/tandem/sim_tick with the outputs at exactly
///    that time, a new person (seed) when the tick's run changes, and exits on the end tick.
/// This loop is not the 1 kHz control loop: it writes to DDS itself.

#include <iosfwd>

#include "tandem/app/node_topics.hpp"
#include "tandem/app/scenario.hpp"

namespace tandem::app {

/// Returns the exit code: 0 the control node ended the run (lock-step) or its clock stopped for
/// 2 s (real-time); 1 no control node within NodeOptions::wait, or (lock-step) it went away.
/// One status line per run and at the end on `log`.
int run_tracking_node(const Scenario& s, const NodeOptions& o, std::ostream& log);

}  // namespace tandem::app
