#include "tandem/app/guiding_runner.hpp"

#include <limits>
#include <cmath>

#include <fmt/format.h>

#include "tandem/app/controller_events.hpp"
#include "tandem/app/joint_columns.hpp"
#include "tandem/app/polyline_distance.hpp"
#include "tandem/app/rms_accumulator.hpp"
#include "tandem/app/run_output.hpp"
#include "tandem/app/sim_run.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/app/run_mcap.hpp"
#include "tandem/interaction/passivity_monitor.hpp"
#include "tandem/interaction/walkthrough.hpp"
#include "tandem/runtime/recorder.hpp"
#include "tandem/runtime/sim_rig.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::app {

namespace {

constexpr double kZeroCrossingBand = 0.005;  // m/s
// Tank books per period: T − T_prev = stored − drawn up to the rounding of two additions on
// energies ≤ T̄ (a few 1e-15 J for the 5 J tank).
constexpr double kBookTolerance = 1e-12;  // J

/// The guided task as one 1 kHz stage: the robot through the cycle's measurement and command,
/// the person (pacing, intent) and the metrics through the simulator's probe and person.
class GuidingProgram : public runtime::Stage {
 public:
  GuidingProgram(const Scenario& s, const GuidingTask& task, double period, GuidingRun& run,
                 const runtime::SimProbe& probe, runtime::SimPerson& person)
      : s_(s),
        task_(task),
        period_(period),
        run_(run),
        probe_(probe),
        person_(person),
        controller_(s.robot_description, *s.tool_description, s.guiding.controller),
        drawn_(task.drawn_path(400)),
        track_(drawn_) {
    const auto n = static_cast<std::size_t>(s.duration / period) + 16;
    for (auto* v : {&run_.t, &run_.velocity, &run_.psi, &run_.psi_velocity, &run_.psi_acceleration, &run_.detected, &run_.inertia, &run_.tank,
                    &run_.baseline_index, &run_.force, &run_.stiffness, &run_.tcp_x, &run_.tcp_y, &run_.tcp_z,
                    &run_.intent_x, &run_.intent_y, &run_.intent_z, &run_.port_force, &run_.port_velocity,
                    &run_.port_energy, &run_.storage, &run_.passivity_margin, &run_.force_norm})
      v->reserve(n);
    for (auto& v : velocity_) v.reserve(n);
    run_.q.reserve(n * s.robot_description.joints.size());
    run_.dot.reserve(n);
    const auto& tank = s.guiding.controller.stability.adaptation.tank;
    run_.metrics.tank_floor = tank.min_energy;
    run_.metrics.min_tank_energy = passive() ? tank.initial_state * tank.initial_state / 2 : 0.0;
    tank0_ = passive() ? tank.initial_state * tank.initial_state / 2 : 0.0;
    for (int j = 0; j < 3; ++j) axes_[j] = s.guiding.controller.admittance.axes_enabled[j] > 0.5;
  }
  const char* name() const noexcept override { return "guiding"; }
  bool passive() const { return s_.guiding.controller.stability.method == "passive"; }

  void update(runtime::Cycle& cy) noexcept override {
    const double t = cy.time;
    const runtime::DriverMeasurement& m = *cy.measurement;
    const Wrench& ft = m.ft;
    if (first_) {
      controller_.reset(m.q, ft);
      monitor_.reset(Vec6::Zero(), s_.guiding.controller.admittance.inertia, tank0_);
      last_tank_ = tank0_;
      first_ = false;
    }
    // The person paces the task by how well the robot follows.
    const Vec3 handle = probe_.handle_position();
    const double lag = (handle - task_.position(tau_)).norm();
    const double tau_next = t < task_.params().start_time ? t : task_.advance(tau_, lag, period_);
    const double rate = (tau_next - tau_) / period_;
    tau_ = tau_next;
    const Vec3 intent = task_.position(tau_);
    person_.set_hand_intent(intent, task_.rate(tau_) * rate);

    interaction::WalkthroughInput in{m.q, ft, m.ft_valid, m.enabling, period_};
    interaction::WalkthroughOutput out;
    controller_.update(in, out);
    cy.command->q_set = out.q_command;
    post_new_events(controller_, posted_, cy.events, kControllerFaultEvent);

    // True TCP velocity (finite difference at the control rate) for the metrics.
    const Vec3 x = probe_.tcp_pose().position;
    const Vec3 v = have_last_ ? Vec3((x - last_x_) / period_) : Vec3::Zero();
    last_x_ = x;
    have_last_ = true;
    const auto& so = out.stability;
    if (out.status == Status::fault && out.trip != interaction::InterlockTrip::none && first_trip_.empty())
      first_trip_ = interaction::to_string(out.trip);  // a static name: formatted in finish()
    // Eq. (3.24) from the port signals: the wrench the admittance was given (none while it
    // holds), its velocity over the step, the inertia of the step, the tank after it.
    // Only the enabled DOFs are the port: after a sync the admittance state carries the robot's
    // motion on the others too, which the next step drops (they hold their reference).
    const Vec6& enabled = s_.guiding.controller.admittance.axes_enabled;
    const Vec6 F_port = out.guiding ? Vec6(out.sensing.wrench_tcp_W.cwiseProduct(enabled)) : Vec6::Zero();
    const Vec6 v_port = out.admittance.velocity.cwiseProduct(enabled);
    const double T_now = passive() ? so.tank_energy : 0.0;
    const bool holds = monitor_.add(F_port, v_port, so.inertia, T_now, period_);
    // Limited while guiding: IK or the joint limiter could not follow, the admittance was synced.
    if (out.guiding && out.status == Status::limited) {
      ++run_.metrics.follow_limited_periods;
      if (run_.metrics.first_passivity_violation < 0) run_.metrics.last_follow_limited_before_violation = t;
    }
    if (!holds && run_.metrics.first_passivity_violation < 0) run_.metrics.first_passivity_violation = t;
    if (passive()) {
      // The tank's own books (issue 15): what changed is what was stored minus what was drawn;
      // a draw that came back limited is an Algorithm 1 plan the tank could not pay.
      if (std::abs(T_now - last_tank_ - (so.tank_stored - so.tank_drawn)) > kBookTolerance) ++run_.metrics.book_errors;
      if (so.tank_limited) ++run_.metrics.limited_draws;
      if (so.step_scaled) ++run_.metrics.scaled_steps;
      last_tank_ = T_now;
    }
    if (passive() && out.guiding) run_.metrics.min_tank_energy = std::min(run_.metrics.min_tank_energy, so.tank_energy);
    if (so.detected && run_.metrics.first_detection < 0) run_.metrics.first_detection = t;
    run_.metrics.max_inertia = std::max(run_.metrics.max_inertia, so.inertia.head<3>().maxCoeff());

    const bool running = t >= task_.params().start_time && !done_;
    if (running) {
      force_.add(out.sensing.wrench_tcp_W.head<3>().norm());
      for (int j = 0; j < 3; ++j)
        if (axes_[j]) velocity_[j].push_back(v[j]);
      if (!drawn_.empty() && tau_ >= task_.path_start_tau()) {
        // The dot: the TCP projected radially onto the sphere (the beam points at the centre).
        const Vec3 c = task_.sphere_centre();
        const Vec3 d = c + task_.params().sphere_radius * (x - c).normalized();
        tracking_.add(track_(d));
        run_.dot.push_back(d);
      }
    }
    // Done: the task clock has run out and the handle has reached the last intent point.
    // A tripped interlock latches (the robot holds until acknowledged): the task is not done.
    if (!done_ && first_trip_.empty() && task_.paced() && tau_ >= task_.duration() &&
        lag < 2 * task_.params().pacing_lag) {
      done_ = true;
      run_.metrics.completed = true;
      run_.metrics.completion_time = t - task_.params().start_time;
    }

    run_.t.push_back(t);
    const Vec3 axis = task_.params().task == "push"       ? task_.params().push_axis.normalized()
                      : task_.params().task == "brushing" ? Vec3::UnitY()
                                                          : Vec3::UnitX();
    run_.velocity.push_back(v.dot(axis));
    run_.psi.push_back(so.psi);
    run_.psi_velocity.push_back(so.psi_velocity);
    run_.psi_acceleration.push_back(so.psi_acceleration);
    run_.detected.push_back(so.detected ? 1.0 : 0.0);
    run_.inertia.push_back(so.inertia.head<3>().maxCoeff());
    run_.tank.push_back(so.tank_energy);
    run_.baseline_index.push_back(so.baseline_index);
    run_.force.push_back(out.sensing.wrench_tcp_W.head<3>().dot(axis));
    run_.stiffness.push_back(probe_.hand_behaviour().arm_stiffness(t));
    run_.tcp_x.push_back(x.x());
    run_.tcp_y.push_back(x.y());
    run_.tcp_z.push_back(x.z());
    for (std::size_t j = 0; j < s_.robot_description.joints.size(); ++j)
      run_.q.push_back(j < static_cast<std::size_t>(cy.measurement->q.size()) ? cy.measurement->q[static_cast<Eigen::Index>(j)]
                                                                              : std::numeric_limits<double>::quiet_NaN());
    const Vec3 target = task_.tcp_target(tau_);  // comparable with the TCP columns
    run_.intent_x.push_back(target.x());
    run_.intent_y.push_back(target.y());
    run_.intent_z.push_back(target.z());
    run_.port_force.push_back(F_port.head<3>().dot(axis));
    run_.force_norm.push_back(out.sensing.wrench_tcp_W.head<3>().norm());
    run_.port_velocity.push_back(v_port.head<3>().dot(axis));
    run_.port_energy.push_back(monitor_.port_energy());
    run_.storage.push_back(monitor_.storage());
    run_.passivity_margin.push_back(monitor_.margin());
  }

  bool done() const { return done_; }
  /// `events`: the cell's log, which holds the controller's events (posted each period).
  void finish(double sim_time, const runtime::EventLog& events) {
    auto& m = run_.metrics;
    if (!first_trip_.empty()) m.first_trip = std::string(first_trip_);
    if (!task_.paced()) {  // push: the run's length; done when pushed to the end without a trip
      m.completed = first_trip_.empty();
      m.completion_time = sim_time - task_.params().start_time;
    }
    m.zero_crossings = 0;
    for (const auto& vj : velocity_) m.zero_crossings += zero_crossings(vj, kZeroCrossingBand);
    m.force_rms = force_.rms();
    m.tracking_error_rms = tracking_.rms();
    m.adaptations = controller_.stability().adaptations();
    m.passivity_violations = monitor_.violations();
    m.passivity_worst_margin = monitor_.samples() > 0 ? monitor_.worst_margin() : 0.0;
    m.passivity_tolerance = monitor_.tolerance();
    m.port_energy = monitor_.port_energy();
    m.fault_events = static_cast<long>(controller_.event_count());
    if (controller_.stored_events() > 0) m.first_fault_time = controller_.event(0).time;
    m.first_faults = events.first(kControllerFaultEvent, 5);
    OscillationMetricsParams op;
    op.level = s_.guiding.oscillation_level;
    m.episodes = oscillation_episodes(run_.velocity, period_, op);
  }

 private:
  const Scenario& s_;
  const GuidingTask& task_;
  double period_;
  GuidingRun& run_;
  const runtime::SimProbe& probe_;
  runtime::SimPerson& person_;
  std::string_view first_trip_;  // a static name, kept as is in the loop
  interaction::WalkthroughController controller_;
  std::size_t posted_ = 0;  // controller events posted to the cell's log
  std::vector<Vec3> drawn_;
  PolylineDistance track_{drawn_};
  bool axes_[3] = {true, true, true};
  std::vector<double> velocity_[3];
  Accumulator force_, tracking_;
  interaction::PassivityMonitor monitor_;
  double tank0_ = 0, last_tank_ = 0;
  double tau_ = 0;
  bool first_ = true, done_ = false, have_last_ = false;
  Vec3 last_x_{Vec3::Zero()};
};

}  // namespace

GuidingRun simulate_guiding(const Scenario& s, bool progress, const std::vector<runtime::Stage*>& stages_before,
                            const std::vector<runtime::Stage*>& stages_after) {
  const model::RobotDescription& robot = s.robot_description;
  const model::ToolDescription& tool = *s.tool_description;
  sim::HandBehaviour hand = s.operator_behaviour;
  if (hand.grasps.empty()) hand.grasps = {{0.2, s.duration + 1.0}};
  sim::Cell cell(robot, tool, s.cell, true, hand);
  const GuidingTask task(s.guiding.task, cell.tcp_pose().position, cell.handle_position());
  GuidingRun run;
  const double period = 1.0 / s.controller_rate;
  run.drawn_path = task.drawn_path(400);
  runtime::SimRig rig(cell, period);
  GuidingProgram program(s, task, period, run, rig.probe, rig.person);
  rig.add(stages_before).add(program).add(stages_after);
  // Until the duration, or 0.3 s after the task is done (checked after every physics step).
  double done_at = -1;
  const runtime::SimRunStats stats =
      run_with_progress(rig, robot.home, s.name, progress, s.duration, std::numeric_limits<long>::max(), [&] {
        if (!(cell.time() < s.duration)) return true;
        if (program.done() && done_at < 0) done_at = cell.time();
        return done_at >= 0 && cell.time() > done_at + 0.3;
      }, 400);
  run.metrics.wall_time = stats.wall_time;
  run.metrics.sim_time = cell.time();
  program.finish(cell.time(), rig.events);
  run.events = rig.events;
  return run;
}

RunResult run_guiding(const Scenario& s, const RunOptions& o) {
  GuidingRun run = simulate_guiding(s, o.progress, o.stages_before, o.stages_after);
  const GuidingMetrics& m = run.metrics;
  RunResult r;
  r.scenario = s.name;
  double longest = 0, first_onset = -1, first_settle = -1, first_freq = 0, first_growth = 0;
  for (const auto& e : m.episodes) longest = std::max(longest, e.end - e.onset);
  if (!m.episodes.empty()) {
    first_onset = m.episodes.front().onset;
    first_settle = m.episodes.front().end - m.episodes.front().onset;
    first_freq = m.episodes.front().frequency_hz;
    first_growth = m.episodes.front().growth;
  }
  r.metrics = {
      {"completion_time_s", "task completion time", m.completion_time, "s"},
      {"completed", "task completed without an interlock trip (1) or not (0)", m.completed ? 1.0 : 0.0, ""},
      {"velocity_zero_crossings", "velocity zero crossings (5 mm/s band)", static_cast<double>(m.zero_crossings), ""},
      {"force_rms", "contact force RMS", m.force_rms, "N"},
      {"tracking_error_rms_mm", "laser dot to drawn path, RMS", 1e3 * m.tracking_error_rms, "mm"},
      {"adaptations", "adaptations (inertia increases / baseline raises)", static_cast<double>(m.adaptations), ""},
      {"max_inertia", "largest translational inertia", m.max_inertia, "kg"},
      {"min_tank_energy", "lowest tank energy (passive method)", m.min_tank_energy, "J"},
      {"passivity_violations", "periods violating eq. 3.24 (port energy >= dH + dT)", static_cast<double>(m.passivity_violations), ""},
      {"passivity_worst_margin_j", "smallest margin of eq. 3.24 over the periods", m.passivity_worst_margin, "J"},
      {"passivity_tolerance_j", "tolerance of the eq. 3.24 check (rounding)", m.passivity_tolerance, "J"},
      {"port_energy_j", "energy in through the admittance port", m.port_energy, "J"},
      {"first_passivity_violation_s", "first period violating eq. 3.24 (-1: none)", m.first_passivity_violation, "s"},
      {"follow_limited_periods", "guiding periods with status limited (IK / joint limiter sync, or speed clamp)", static_cast<double>(m.follow_limited_periods), ""},
      {"last_follow_limited_before_violation_s", "last such period up to the first violation (-1: none)", m.last_follow_limited_before_violation, "s"},
      {"tank_limited_draws", "tank draws that came back limited (passive)", static_cast<double>(m.limited_draws), ""},
      {"scaled_steps", "inertia steps scaled: velocity above the bound (passive)", static_cast<double>(m.scaled_steps), ""},
      {"tank_book_errors", "periods whose tank change is not stored - drawn (passive)", static_cast<double>(m.book_errors), ""},
      {"oscillation_episodes", fmt::format("oscillation episodes (> 5 Hz, {:g} m/s RMS)", s.guiding.oscillation_level), static_cast<double>(m.episodes.size()), ""},
      {"first_oscillation_onset_s", "first oscillation: onset", first_onset, "s"},
      {"first_oscillation_duration_s", "first oscillation: onset to non-oscillating", first_settle, "s"},
      {"first_oscillation_frequency_hz", "first oscillation: frequency", first_freq, "Hz"},
      {"first_oscillation_growth", "first oscillation: envelope growth over 0.3 s", first_growth, "x"},
      {"longest_oscillation_s", "longest oscillation episode", longest, "s"},
      {"first_detection_s", "first detection (debounced psi > epsilon)", m.first_detection, "s"},
      {"fault_events", "controller fault events (interlocks, IK, readings)", static_cast<double>(m.fault_events), ""},
      {"sim_time_s", "simulated time", m.sim_time, "s"},
      {"wall_time_s", "wall-clock time", m.wall_time, "s"},
      {"real_time_factor", "real-time factor", m.sim_time / std::max(m.wall_time, 1e-9), "x"},
  };
  if (s.guiding.task.task != "push" && !m.completed)
    r.failed_checks.push_back(fmt::format("the task was not completed within {:g} s", s.duration));
  const std::string& method_name = s.guiding.controller.stability.method;
  // The baselines change M without a tank: eq. (3.24) is reported for them, not required.
  if ((method_name == "passive" || method_name == "none") && m.passivity_violations > 0)
    r.failed_checks.push_back(fmt::format("eq. 3.24 violated in {} periods (worst margin {:.3g} J, tolerance {:.3g} J)",
                                          m.passivity_violations, m.passivity_worst_margin, m.passivity_tolerance));
  if (method_name == "passive" && m.limited_draws > 0)
    r.failed_checks.push_back(fmt::format("{} tank draws came back limited (an Algorithm 1 step or a sync the tank could not pay)", m.limited_draws));
  if (method_name == "passive" && m.book_errors > 0)
    r.failed_checks.push_back(fmt::format("{} periods in which the tank changed by more or less than stored - drawn", m.book_errors));
  if (m.fault_events > 0)
    r.failed_checks.push_back(fmt::format("{} controller fault events (first: {}{})", m.fault_events, m.first_faults,
                                          m.first_trip.empty() ? "" : "; interlock trip: " + m.first_trip));
  if (s.checks.max_oscillation_time > 0 && longest > s.checks.max_oscillation_time)
    r.failed_checks.push_back(fmt::format("an oscillation lasted {:.3f} s > {:g} s", longest, s.checks.max_oscillation_time));

  r.folder = start_run_folder(o, s);
  write_summary(r);
  const long every = std::max(1L, std::lround(s.controller_rate / s.record_rate));
  std::vector<std::string> columns = {"t", "velocity", "psi", "psi_velocity_term", "psi_acceleration_term", "detected", "inertia", "tank_energy", "baseline_index", "force",
                                      "arm_stiffness", "tcp_x", "tcp_y", "tcp_z", "intent_x", "intent_y", "intent_z", "port_force", "port_velocity",
                                      "port_energy", "storage", "passivity_margin"};
  const std::size_t first_q = columns.size(), dof = s.robot_description.joints.size();
  append_joint_columns(columns, static_cast<int>(dof));
  runtime::Recorder log(columns, run.t.size() / static_cast<std::size_t>(every) + 2);
  for (std::size_t i = 0; i < run.t.size(); i += static_cast<std::size_t>(every)) {
    log.new_row();
    const double row[] = {run.t[i], run.velocity[i], run.psi[i], run.psi_velocity[i], run.psi_acceleration[i], run.detected[i], run.inertia[i], run.tank[i],
                          run.baseline_index[i], run.force[i], run.stiffness[i], run.tcp_x[i], run.tcp_y[i],
                          run.tcp_z[i], run.intent_x[i], run.intent_y[i], run.intent_z[i], run.port_force[i], run.port_velocity[i],
                          run.port_energy[i], run.storage[i], run.passivity_margin[i]};
    for (std::size_t c = 0; c < std::size(row); ++c) log.set(c, row[c]);
    for (std::size_t j = 0; j < dof && (i + 1) * dof <= run.q.size(); ++j) log.set(first_q + j, run.q[i * dof + j]);
  }
  log.write_csv(r.folder / "signals.csv");
  run.events.write_csv(r.folder / "events.csv");
  write_run_mcap(r.folder, s,
                 {&log, &run.events,
                  {{{"psi", "psi"}, {"tank_j", "tank_energy"}, {"inertia", "inertia"}, {"stiffness", "arm_stiffness"}},
                   {{"epsilon", s.guiding.controller.stability.index.threshold}}}});

  std::vector<std::pair<double, double>> bands;
  for (const auto& e : m.episodes) bands.push_back({e.onset, e.end});
  const auto eps = s.guiding.controller.stability.index.threshold;
  std::vector<double> eps_line(run.t.size(), eps);
  std::vector<PlotSpec> panels = {
      {"TCP velocity along the main axis of the task; shaded: oscillation (> 5 Hz)", "time [s]", "velocity [m/s]",
       {{"velocity", run.t, run.velocity}}, bands},
      {"Detection index psi (eq. 3.8) and the debounced flag", "time [s]", "psi [-]",
       {{"psi", run.t, run.psi}, {"threshold epsilon", run.t, eps_line}, {"detected (flag)", run.t, run.detected}},
       bands},
      {"Admittance inertia (largest translational)", "time [s]", "inertia [kg]", {{"M", run.t, run.inertia}}, bands},
      {"Operator arm stiffness", "time [s]", "stiffness [N/m]", {{"K arm", run.t, run.stiffness}}, bands}};
  const std::string method = s.guiding.controller.stability.method;
  if (method == "passive")
    panels.push_back({"Energy tank (eq. 3.16); never below delta", "time [s]", "energy [J]",
                      {{"T", run.t, run.tank}, {"delta", run.t, std::vector<double>(run.t.size(), m.tank_floor)}},
                      bands});
  else if (method != "none")
    panels.push_back({method == "vibration_index" ? "Vibration index (ref. [18])" : "FFT instability index (ref. [26])",
                      "time [s]", method == "vibration_index" ? "index [m/s^2]" : "index [N]",
                      {{"index", run.t, run.baseline_index}}, bands});
  write_svg(r.folder / "stability.svg", render_svg_stack(panels));
  std::vector<std::string> figures = {"stability.svg"};
  if (!run.dot.empty()) {
    std::vector<double> dx, dy, px, py;
    for (const auto& d : run.dot) {
      dx.push_back(d.x());
      dy.push_back(d.y());
    }
    // The drawn path is where the task put it; rebuild it from the start handle position.
    for (const auto& p : run.drawn_path) {
      px.push_back(p.x());
      py.push_back(p.y());
    }
    write_svg(r.folder / "tracking.svg",
              render_svg_plot({"Laser dot on the sphere, seen from above (world x-y)", "x [m]", "y [m]",
                               {{"drawn path", px, py}, {"laser dot", dx, dy}}, {}}));
    figures.push_back("tracking.svg");
  }
  write_run_report(r, s.description + "\n\nStability method: " + method, "Files: signals.csv, events.csv (the controller's faults), run.mcap (Foxglove/Lichtblick), config.yaml, summary.json.",
                   {{"Stability", "As thesis fig. 3.10: velocity, detection index with its flag, inertia, tank energy (or the baseline's index).", figures}});
  return r;
}

}  // namespace tandem::app
