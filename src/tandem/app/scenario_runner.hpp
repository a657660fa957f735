#pragma once
/// Runs a scenario in the MuJoCo cell and writes its run folder: config.yaml (resolved),
/// model.xml (the generated MuJoCo model), signals.csv, summary.json, SVG plots and report.html.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/app/driver_choice.hpp"
#include "tandem/app/scenario.hpp"

namespace tandem::runtime {
class Stage;
class LogSink;
class JitterHistogram;
class CellEventPublisher;
}

namespace tandem::app {

class SafetyTrackingSource;
class CellSchedulerLink;

struct RunOptions {
  std::filesystem::path runs_root = "runs";
  bool progress = true;            ///< progress bar on stderr (terminals only)
  std::optional<int> seed;         ///< overrides cell.seed
  std::optional<double> duration;  ///< overrides duration (s)
  /// prediction_loop only: the configurations to run ("cbf,cbf+prediction,prediction") and the
  /// number of people (seeds cell.seed …), instead of the scenario's.
  std::optional<std::string> configurations;
  std::optional<int> people;
  /// The robot behind the loop (--driver): the MuJoCo cell unless a real driver is chosen.
  DriverChoice driver;
  /// Periods the simulated worker lane takes for a job (ported runners: walk-through); 0 gives
  /// the run that did the work inside the control period.
  int worker_latency_periods = 0;
  /// Tests: stages run before and after a ported runner's own ones each period (not owned),
  /// e.g. to count the allocations of exactly the runner's stages.
  std::vector<runtime::Stage*> stages_before, stages_after;
  /// `tandem run --live`: the channels of the run that run.mcap holds go to this sink while
  /// it runs (through a RecorderTap, off the loop), and that run is paced to `live_pace` x
  /// real time. Not owned; null: no live stream (and no pacing). Safety, cartesian_tracking (demo),
  /// walkthrough and coaching scenarios (live_run.cpp).
  runtime::LogSink* live = nullptr;
  double live_pace = 1.0;
  /// Filled by the live run when not null: its pacing (wake-up lateness, ns) and overruns.
  runtime::JitterHistogram* live_lateness = nullptr;
  long* live_overruns = nullptr;
  /// Safety scenarios: the tracked person from this source instead of the in-process tracking
  /// stage (`tandem node control`). Not owned; null: in-process.
  SafetyTrackingSource* safety_tracking = nullptr;
  /// Safety scenarios: every run paced to this x real time (0: as fast as it can; --live's
  /// run takes live_pace). Cell-assembly scenarios: the production runs (`tandem node control`
  /// in real time; teaching and correction run as fast as they can).
  double pace = 0.0;
  /// Cell-assembly scenarios: the task events (cell side) and the schedules in force (scheduler
  /// side) go to this publisher (rt/tandem/events, rt/tandem/schedule). Not owned; null: none.
  runtime::CellEventPublisher* cell_events = nullptr;
  /// Cell-assembly scenarios: the scheduler behind this link instead of the in-process one
  /// (`tandem node control` with `tandem node scheduler`). Not owned; null: in-process.
  CellSchedulerLink* cell_scheduler = nullptr;
};

struct MetricValue {
  std::string key;    ///< JSON name, e.g. "tcp_error_max_mm"
  std::string label;  ///< table text
  double value;
  std::string unit;
};

struct RunResult {
  std::string scenario;
  std::filesystem::path folder;
  std::vector<MetricValue> metrics;
  std::vector<std::string> failed_checks;  ///< empty: passed
  bool passed() const { return failed_checks.empty(); }
  double metric(const std::string& key) const;  ///< throws std::out_of_range
  nlohmann::json to_json() const;
};

/// Applies the options to a loaded scenario (validated like the file).
Scenario with_options(Scenario s, const RunOptions& o);

/// Runs and writes the folder. Throws std::runtime_error if writing fails.
RunResult run_scenario(const Scenario& scenario, const RunOptions& options);

/// Fixed-width metrics table for the terminal.
std::string format_metrics_table(const RunResult& r);

}  // namespace tandem::app
