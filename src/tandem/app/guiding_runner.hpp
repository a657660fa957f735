#pragma once
/// Runs a guiding scenario (type: guiding) in the MuJoCo cell: a simulated operator guides the
/// robot through a task while the ch. 3 stability adaptation (or a baseline) keeps the
/// admittance stable. simulate_guiding() runs without writing anything (the study calls it
/// many times); run_guiding() also writes the run folder with plots like thesis fig. 3.10.

#include <string>
#include <vector>

#include "tandem/app/oscillation_metrics.hpp"
#include "tandem/app/scenario_runner.hpp"

namespace tandem::app {

/// Per-run measures (thesis sec. 3.5.1-3.5.3).
struct GuidingMetrics {
  double completion_time = 0;    ///< s from the hand starting to move to the task done (push: run length)
  bool completed = false;
  int zero_crossings = 0;        ///< of the TCP Cartesian velocity components that move (5 mm/s band)
  double force_rms = 0;          ///< N, contact-force estimate while the task runs
  double tracking_error_rms = 0; ///< m, laser_tracking: dot on the sphere to the drawn path (else 0)
  long adaptations = 0;          ///< inertia increases (passive) or baseline raises
  double max_inertia = 0;        ///< kg, largest translational inertia reached
  double min_tank_energy = 0;    ///< J over every control period (passive; else 0)
  double tank_floor = 0;         ///< δ, J
  std::vector<OscillationEpisode> episodes;  ///< high-frequency oscillation of the TCP velocity
  double first_detection = -1;   ///< s: first debounced ψ > ε (−1: none)
  long fault_events = 0;         ///< controller events (interlock trips, bad readings, IK failures)
  std::string first_faults;      ///< the first few, "kind at t s"
  double wall_time = 0, sim_time = 0;
};

struct GuidingRun {
  GuidingMetrics metrics;
  // 1 kHz traces for plots (t, velocity along the main axis, ψ, flag, inertia, tank, index, force).
  std::vector<double> t, velocity, psi, psi_velocity, psi_acceleration, detected, inertia, tank, baseline_index, force, stiffness;
  std::vector<double> tcp_x, tcp_y, tcp_z, intent_x, intent_y, intent_z;
  std::vector<Vec3> dot;         ///< laser_tracking: the dot on the sphere during the path phase
  std::vector<Vec3> drawn_path;  ///< laser_tracking: the path drawn on the sphere
};

/// Simulates the scenario; nothing is written. Throws std::runtime_error if the cell fails.
GuidingRun simulate_guiding(const Scenario& s, bool progress = false);

/// simulate_guiding() plus the run folder (config, model, signals.csv, summary, plots, report).
RunResult run_guiding(const Scenario& s, const RunOptions& o);

}  // namespace tandem::app
