#pragma once
/// Runs a guiding scenario (type: guiding) in the MuJoCo cell: a simulated operator guides the
/// robot through a task while the ch. 3 stability adaptation (or a baseline) keeps the
/// admittance stable. simulate_guiding() runs without writing anything (the study calls it
/// many times); run_guiding() also writes the run folder with plots like thesis fig. 3.10.

#include <string>
#include <vector>

#include "tandem/app/oscillation_metrics.hpp"
#include "tandem/app/scenario_runner.hpp"
#include "tandem/runtime/event_log.hpp"

namespace tandem::app {

/// Per-run measures (thesis sec. 3.5.1-3.5.3).
struct GuidingMetrics {
  double completion_time = 0;    ///< s from the hand starting to move to the task done (push: run length)
  bool completed = false;        ///< the task ended (push: the run did) and no interlock tripped
  int zero_crossings = 0;        ///< of the TCP Cartesian velocity components that move (5 mm/s band)
  double force_rms = 0;          ///< N, contact-force estimate while the task runs
  double tracking_error_rms = 0; ///< m, laser_tracking: dot on the sphere to the drawn path (else 0)
  long adaptations = 0;          ///< inertia increases (passive) or baseline raises
  double max_inertia = 0;        ///< kg, largest translational inertia reached
  double min_tank_energy = 0;    ///< J over every control period (passive; else 0)
  double tank_floor = 0;         ///< δ, J
  /// Passivity of the admittance port with its tank, eq. (3.24), checked at every control period
  /// from the logged port signals (interaction/passivity_monitor.hpp); the tank term is 0 for
  /// the methods without a tank.
  long passivity_violations = 0;
  double passivity_worst_margin = 0;  ///< J, min over the periods of E_in − ΔH − ΔT
  double passivity_tolerance = 0;     ///< J, the tolerance at the end of the run
  double port_energy = 0;             ///< J, E_in = Σ Fᵀẋ Δt at the end of the run
  double first_passivity_violation = -1;  ///< s, −1: none
  /// Guiding periods with status `limited`: the robot could not follow the admittance (IK failure
  /// or the joint limiter; the controller then syncs the admittance to what was commanded, a
  /// velocity change that does not pass through the port) or the admittance's speed clamp hit;
  /// and the last such period up to the first violation of eq. (3.24).
  long follow_limited_periods = 0;
  double last_follow_limited_before_violation = -1;  ///< s, −1: none
  long limited_draws = 0;   ///< passive: tank draws that came back `limited` (plan not paid)
  long scaled_steps = 0;    ///< passive: increases scaled because the velocity exceeded X̄
  long book_errors = 0;     ///< passive: periods with T − T_prev ≠ stored − drawn (beyond 1e-12 J)
  std::vector<OscillationEpisode> episodes;  ///< high-frequency oscillation of the TCP velocity
  double first_detection = -1;   ///< s: first debounced ψ > ε (−1: none)
  long fault_events = 0;         ///< controller events (interlock trips, bad readings, IK failures)
  std::string first_faults;      ///< the first few, "kind at t s"
  double first_fault_time = -1;  ///< s (controller clock), −1: none
  std::string first_trip;        ///< kind of the first interlock trip that faulted (max_force, motion_without_force…)
  double wall_time = 0, sim_time = 0;
};

struct GuidingRun {
  GuidingMetrics metrics;
  runtime::EventLog events;  ///< the cell's events (the controller's faults among them): events.csv
  // 1 kHz traces for plots (t, velocity along the main axis, ψ, flag, inertia, tank, index, force).
  std::vector<double> force_norm;  ///< N, ‖F‖ of the contact-force estimate (what the interlock sees)
  std::vector<double> t, velocity, psi, psi_velocity, psi_acceleration, detected, inertia, tank, baseline_index, force, stiffness;
  std::vector<double> tcp_x, tcp_y, tcp_z, intent_x, intent_y, intent_z;
  std::vector<double> q;  ///< rad, the measured joint angles, dof per sample (row-major)
  /// Port of the admittance (world frame, the main axis of the task): wrench given to it and
  /// its velocity; E_in, the storage H = ½ ẋᵀMẋ and the margin of eq. (3.24), all J.
  std::vector<double> port_force, port_velocity, port_energy, storage, passivity_margin;
  std::vector<Vec3> dot;         ///< laser_tracking: the dot on the sphere during the path phase
  std::vector<Vec3> drawn_path;  ///< laser_tracking: the path drawn on the sphere
};

/// Simulates the scenario; nothing is written. Throws std::runtime_error if the cell fails.
/// stages_before/after (tests; not owned) run before and after the guiding stage each period.
GuidingRun simulate_guiding(const Scenario& s, bool progress = false,
                            const std::vector<runtime::Stage*>& stages_before = {},
                            const std::vector<runtime::Stage*>& stages_after = {});

/// simulate_guiding() plus the run folder (config, model, signals.csv, summary, plots, report).
RunResult run_guiding(const Scenario& s, const RunOptions& o);

}  // namespace tandem::app
