#pragma once
/// `tandem node control <scenario>`: the safety scenario's robot, path, safety layer and ground
/// truth (the in-process runner, run_safety) with the tracking node's output in place of the
/// in-process tracking stage (TrackingLink). Real-time mode: each run paced to the wall clock,
/// the cell's state and rt/clock published from the recorder-tap position (DdsRunPublisher: an
/// SPSC ring to a thread of its own), the capsules read wait-free from mailboxes. Lock-step
/// (--lockstep): simulated time, every period answered, the in-process run's summary.json.
/// The run folder also gets node.json (the link's figures: answers and waits, or the
/// lost/known events).

#include <nlohmann/json.hpp>

#include "tandem/app/node_topics.hpp"
#include "tandem/app/scenario_runner.hpp"

namespace tandem::app {

struct ControlNodeResult {
  RunResult run;
  nlohmann::json node;  ///< TrackingLink::summary(), and the state publisher's in real-time mode
};

/// ConfigError for a scenario that is not a safety one or bad options; std::runtime_error when
/// no tracking node comes within NodeOptions::wait or (lock-step) it stops answering.
ControlNodeResult run_control_node(const Scenario& s, RunOptions o, const NodeOptions& n);

}  // namespace tandem::app
