#pragma once
/// Runs a `type: walkthrough` scenario: the simulated painter guides the robot with the spray
/// gun along a painting path (teaching, recorded), lets go; the cell rests and the F/T sensor is
/// re-zeroed; then the taught path is played back with nobody touching the robot, while the
/// contact estimate (dynamic vs static-only tool compensation) is monitored.

#include <memory>
#include <string>
#include <vector>

#include "tandem/app/scenario_runner.hpp"
#include "tandem/motion/taught_path.hpp"
#include "tandem/runtime/event_log.hpp"
#include "tandem/runtime/recorder.hpp"

namespace tandem::app {

/// What a walk-through run measured and recorded (what run_walkthrough writes).
struct WalkthroughRun {
  RunResult result;                ///< metrics and checks; no folder
  motion::TaughtPath taught;       ///< the recorded path
  std::vector<Vec3> taught_xyz;    ///< its TCP positions (world, m)
  std::vector<Vec3> played;        ///< the played-back TCP positions (world, m)
  std::shared_ptr<const runtime::Recorder> log;  ///< signals.csv (200 Hz)
  runtime::EventLog events;        ///< the cell's events
  std::string model_xml;           ///< the cell's MuJoCo model
};

/// Simulates the scenario and evaluates it; nothing is written.
WalkthroughRun simulate_walkthrough(const Scenario& s, const RunOptions& o);

RunResult run_walkthrough(const Scenario& s, const RunOptions& o);

}  // namespace tandem::app
