#pragma once
/// run.mcap for the runners whose log is a signals.csv recorder and an event log (demo,
/// walkthrough, guiding, coaching, excitation): /plot/interaction (every row: the interaction
/// fields a runner names), /events (events.csv), and at 50 Hz /plot/signals (whole rows), /scene, /tf and
/// /capsules with the robot's capsules when the rows have joint angles q_1..q_n, or the tip
/// when they have tcp_x, tcp_y, tcp_z. One helper for all of them; after the run, not real-time.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tandem/app/run_log.hpp"
#include "tandem/app/scenario.hpp"
#include "tandem/app/scene_log.hpp"
#include "tandem/model/kinematics.hpp"
#include "tandem/runtime/event_log.hpp"
#include "tandem/runtime/recorder.hpp"

namespace tandem::app {

struct RunMcapSources {
  const runtime::Recorder* signals = nullptr;  ///< signals.csv's rows (column "t" in s)
  const runtime::EventLog* events = nullptr;   ///< events.csv's events
  InteractionFields interaction;               ///< /plot/interaction from signals columns
};

/// /scene, /tf and /capsules at 50 Hz from a signals recorder's rows, one row at a time (a live
/// tap, or add_run_sources() after the run): the robot's link capsules (and the tool's) when the
/// columns have q_1..q_n, else the tip from tcp_x, tcp_y, tcp_z; nothing when neither.
class SignalsScene {
 public:
  SignalsScene(RunLog& log, const Scenario& s, const std::vector<std::string>& columns);
  ~SignalsScene();
  SignalsScene(const SignalsScene&) = delete;
  SignalsScene& operator=(const SignalsScene&) = delete;
  void row(const runtime::Recorder& signals, std::size_t i);

 private:
  std::size_t t_;
  std::vector<std::size_t> q_cols_;
  std::optional<std::size_t> tx_, ty_, tz_;
  bool with_q_ = false;
  std::optional<model::Kinematics> kin_;  // its own: a Kinematics is not thread-safe
  std::unique_ptr<SceneLog> frames_;
  PeriodPicker every_;
  JointVec q_;
};

/// Adds the sources' channels to `log` (metadata: scenario, seed).
void add_run_sources(RunLog& log, const Scenario& s, const RunMcapSources& sources);

/// Writes folder/run.mcap from the sources; returns its size in bytes.
std::uint64_t write_run_mcap(const std::filesystem::path& folder, const Scenario& s, const RunMcapSources& sources);

}  // namespace tandem::app
