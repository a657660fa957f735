#pragma once
/// run.mcap for the runners whose log is a signals.csv recorder and an event log (demo,
/// walkthrough, guiding, coaching, excitation): /plot/interaction (every row: the interaction
/// fields a runner names), /events (events.csv), and at 50 Hz /plot/signals (whole rows), /scene, /tf and
/// /capsules with the robot's capsules when the rows have joint angles q_1..q_n, or the tip
/// when they have tcp_x, tcp_y, tcp_z. One helper for all of them; after the run, not real-time.

#include <filesystem>

#include "tandem/app/run_log.hpp"
#include "tandem/app/scenario.hpp"
#include "tandem/runtime/event_log.hpp"
#include "tandem/runtime/recorder.hpp"

namespace tandem::app {

struct RunMcapSources {
  const runtime::Recorder* signals = nullptr;  ///< signals.csv's rows (column "t" in s)
  const runtime::EventLog* events = nullptr;   ///< events.csv's events
  InteractionFields interaction;               ///< /plot/interaction from signals columns
};

/// Adds the sources' channels to `log` (metadata: scenario, seed).
void add_run_sources(RunLog& log, const Scenario& s, const RunMcapSources& sources);

/// Writes folder/run.mcap from the sources; returns its size in bytes.
std::uint64_t write_run_mcap(const std::filesystem::path& folder, const Scenario& s, const RunMcapSources& sources);

}  // namespace tandem::app
