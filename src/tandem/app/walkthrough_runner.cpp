#include "tandem/app/walkthrough_runner.hpp"

#include <chrono>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "tandem/app/csv_log.hpp"
#include "tandem/app/polyline_distance.hpp"
#include "tandem/app/rms_accumulator.hpp"
#include "tandem/app/painting_path.hpp"
#include "tandem/app/progress_bar.hpp"
#include "tandem/app/report_html.hpp"
#include "tandem/app/run_folder.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/interaction/walkthrough.hpp"
#include "tandem/motion/joint_playback.hpp"
#include "tandem/motion/taught_path.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::app {

namespace {

enum class Phase { teach, pause, approach, playback, done };

/// The whole experiment as one cell component at the control rate.
class WalkthroughProgram : public sim::CellController {
 public:
  WalkthroughProgram(const Scenario& s, const PaintingPath& path, const Vec3& handle_offset, double period)
      : s_(s),
        robot_(s.robot_description),
        tool_(*s.tool_description),
        path_(path),
        handle_offset_(handle_offset),
        period_(period),
        controller_(robot_, tool_, s.walkthrough.controller),
        monitor_(robot_, tool_, s.walkthrough.controller.sensing),
        taught_(robot_.dof()),
        log_(columns(), static_cast<std::size_t>((path.duration() * 2.5 + s.walkthrough.pause_time + 5) * 200)) {
    taught_.reserve(static_cast<std::size_t>(path.duration() / period) + 16);
    last_command_ = robot_.home;
    approach_to_ = robot_.home;
  }
  double period() const override { return period_; }

  static std::vector<std::string> columns() {
    return {"t", "phase", "tcp_x", "tcp_y", "tcp_z", "intent_x", "intent_y", "intent_z", "speed",
            "contact_fx", "contact_fy", "contact_fz", "static_fx", "static_fy", "static_fz",
            "spray", "status", "guiding"};
  }

  void tick(sim::Cell& cell) override {
    const double t = cell.time();
    const sim::RobotState st = cell.read_joint_state();
    const Wrench ft = cell.read_ft();
    const double speed = tcp_speed(cell);  // true TCP speed, for the metrics
    if (first_) {
      controller_.reset(st.q, ft);
      first_ = false;
    }
    Vec3 intent = path_.position(std::min(t, path_.duration())) + handle_offset_;
    double contact = 0, contact_static = 0;
    Vec3 fc = Vec3::Zero(), fs = Vec3::Zero();
    int status = 0;
    bool guiding = false;
    if (phase_ == Phase::teach) {
      cell.set_hand_intent(intent, path_.velocity(t));
      interaction::WalkthroughInput in{st.q, ft, true, cell.hand()->behaviour().grasping(t), period_};
      interaction::WalkthroughOutput out;
      const Status s = controller_.update(in, out);
      cell.command_joint_positions(out.q_command);
      last_command_ = out.q_command;
      status = static_cast<int>(s);
      guiding = out.guiding;
      if (first_trip_.empty() && out.trip != interaction::InterlockTrip::none &&
          out.trip != interaction::InterlockTrip::enabling_released)
        first_trip_ = fmt::format("{} at {:.3f} s (|F| {:.1f} N, speed {:.3f} m/s)", interaction::to_string(out.trip), t,
                                  out.sensing.wrench_tcp_W.head<3>().norm(), out.sensing.sensor.velocity.norm());
      if (usable(s)) {
        taught_.append({t, out.sensing.X_WT, st.q, path_.spray_on(t)});
      } else {
        ++faults_;
      }
      fc = out.sensing.X_WS.rotation() * out.sensing.contact_S.raw.force;
      // Following the intent: the handle against where the hand wants it, while guiding.
      if (guiding && t > path_.duration() * 0.05) follow_.add((cell.handle_position() - intent).norm());
      teach_speed_ = std::max(teach_speed_, speed);
      if (t >= path_.duration()) {
        phase_ = Phase::pause;
        t_phase_ = t;
      }
    } else if (phase_ == Phase::pause) {
      // Released: the hand moves away; the robot holds its last set-point.
      cell.set_hand_intent(intent + Vec3(0, 0, 0.3), Vec3::Zero());
      if (t - t_phase_ >= s_.walkthrough.pause_time) {
        try {
          playback_ = std::make_unique<motion::JointPlayback>(taught_, robot_, s_.walkthrough.playback);
          // The robot ended teaching near, not at, the taught start: go there first.
          JointVec qd, qdd;
          bool spray = false;
          playback_->sample(0.0, approach_to_, qd, qdd, spray);
          phase_ = Phase::approach;
          t_phase_ = t;
        } catch (const std::exception& e) {  // e.g. a taught sample beyond a joint limit
          playback_error_ = e.what();
          phase_ = Phase::done;
        }
      }
    } else if (phase_ == Phase::approach) {
      // A minimum-jerk joint move to the start of the taught path (kApproachTime).
      cell.set_hand_intent(intent + Vec3(0, 0, 0.3), Vec3::Zero());
      const double tau = std::clamp((t - t_phase_) / kApproachTime, 0.0, 1.0);
      const double sm = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
      cell.command_joint_positions(last_command_ + sm * (approach_to_ - last_command_));
      if (tau >= 1.0) {
        // At rest at the start: re-zero (eq. 2.7), then play back with nobody touching.
        if (t - t_phase_ >= kApproachTime + 0.3) {
          monitor_.reset(st.q);
          rezero_ok_ = monitor_.zero(st.q, ft) == Status::ok;
          phase_ = Phase::playback;
          t_phase_ = t;
        }
      }
    } else if (phase_ == Phase::playback) {
      cell.set_hand_intent(intent + Vec3(0, 0, 0.3), Vec3::Zero());
      const double tp = t - t_phase_;
      JointVec q, qd, qdd;
      bool spray = false;
      playback_->sample(tp, q, qd, qdd, spray);
      cell.command_joint_positions(q);
      interaction::ContactReading r;
      monitor_.update(st.q, ft, true, period_, r);
      fc = r.X_WS.rotation() * r.contact_S.raw.force;
      fs = r.X_WS.rotation() * r.static_S.raw.force;
      contact = r.contact_S.raw.force.norm();
      // Diagnosis: the same compensation fed the true sensor motion of the previous sample.
      interaction::SensorMotion truth;
      cell.true_sensor_motion(truth.acceleration, truth.angular_velocity, truth.angular_acceleration, truth.gravity);
      interaction::ContactEstimate ce;
      monitor_.compensation().contact(ft, truth, ce, true);
      if (tp > 0.2) residual_true_.add(ce.raw.force.norm());
      contact_static = r.static_S.raw.force.norm();
      // Skip the first 0.2 s while the estimator settles after the rest.
      if (tp > 0.2) {
        residual_.add(contact);
        residual_static_.add(contact_static);
        play_speed_ = std::max(play_speed_, speed);
        played_.push_back(cell.tcp_pose().position);
        played_time_.push_back(playback_->taught_time(tp));
        played_tp_.push_back(tp);
        played_speed_.add(speed);
      }
      if (tp >= playback_->duration() + 0.5) phase_ = Phase::done;
    }
    (void)contact;
    (void)contact_static;
    if (k_++ % 5 == 0) {  // 200 Hz log
      log_.new_row();
      const Vec3 x = cell.tcp_pose().position;
      const double v[] = {t, static_cast<double>(phase_), x.x(), x.y(), x.z(), intent.x(), intent.y(), intent.z(),
                          speed, fc.x(), fc.y(), fc.z(), fs.x(), fs.y(), fs.z(),
                          path_.spray_on(t) ? 1.0 : 0.0, static_cast<double>(status), guiding ? 1.0 : 0.0};
      for (std::size_t c = 0; c < std::size(v); ++c) log_.set(c, v[c]);
    }
  }

  double tcp_speed(sim::Cell& cell) {
    const Pose X = cell.tcp_pose();
    const double v = have_last_ ? (X.position - last_tcp_).norm() / period_ : 0.0;
    last_tcp_ = X.position;
    have_last_ = true;
    return v;
  }

  bool done() const { return phase_ == Phase::done; }
  Phase phase() const { return phase_; }
  const motion::TaughtPath& taught() const { return taught_; }
  const SignalLog& log() const { return log_; }
  const interaction::WalkthroughController& controller() const { return controller_; }

  Accumulator follow_, residual_, residual_static_, residual_true_;
  double teach_speed_ = 0, play_speed_ = 0;
  long faults_ = 0;
  std::string first_trip_;
  std::string playback_error_;
  static constexpr double kApproachTime = 1.0;  // s
  bool rezero_ok_ = false;
  std::vector<Vec3> played_;
  std::vector<double> played_time_, played_tp_;  // taught time, playback time (s)
  Accumulator played_speed_;                     // true TCP speed (m/s) at the played samples
  std::unique_ptr<motion::JointPlayback> playback_;

 private:
  const Scenario& s_;
  const model::RobotDescription& robot_;
  const model::ToolDescription& tool_;
  const PaintingPath& path_;
  Vec3 handle_offset_;
  double period_;
  interaction::WalkthroughController controller_;
  interaction::ContactSensing monitor_;
  motion::TaughtPath taught_;
  SignalLog log_;
  Phase phase_ = Phase::teach;
  JointVec last_command_, approach_to_;
  double t_phase_ = 0;
  bool first_ = true;
  long k_ = 0;
  Vec3 last_tcp_{Vec3::Zero()};
  bool have_last_ = false;
};

/// What the drive lets the timed playback error be (derivation in docs/walkthrough.md).
struct TimedErrorBudget {
  double delay = 0;          ///< s, set-point to motion
  double lag_tolerance = 0;  ///< s, allowed difference of the fitted lag from `delay`
  double limit = 0;          ///< m, RMS
};

/// The TCP at time t is where the set-point commanded at t - d puts it, so at the taught time of
/// t it is behind by about |v| d along the path: RMS timed error = v_rms d. The drive
/// (sim/position_servo.hpp) uses a set-point delay_cycles command periods after it arrives and
/// holds it for one period (on average half a period late; interpolating adds a whole period):
/// d = (delay_cycles + 1/2 [+ 1]) T_c. Its PID with velocity feed-forward has three integrators
/// in the loop, so it follows a constant acceleration without error; what is left grows with the
/// jerk, |q'''| / w^3 (w = 2 pi 15 Hz: 1.2e-6 s^3, about 0.07 mm at the 54 m/s^3 peak jerk of a
/// 1.2 m, 1.1 s minimum-jerk stroke). The lag fitted to the run may differ from d by one command
/// period (the hold's phase and the order of control and physics steps within a period), and
/// the limit gives that period too: limit = v_rms (d + T_c) + 0.1 mm.
TimedErrorBudget timed_error_budget(const sim::ServoParams& sp, double speed_rms) {
  TimedErrorBudget b;
  b.delay = (sp.delay_cycles + 0.5 + (sp.interpolate ? 1.0 : 0.0)) * sp.command_period;
  b.lag_tolerance = sp.command_period;
  b.limit = speed_rms * (b.delay + sp.command_period) + 1e-4;
  return b;
}

/// Taught TCP position at taught time tt (linear between samples).
Vec3 taught_position_at(const motion::TaughtPath& p, double tt) {
  const auto& s = p.samples();
  if (tt <= s.front().t) return s.front().pose.position;
  if (tt >= s.back().t) return s.back().pose.position;
  const auto it = std::lower_bound(s.begin(), s.end(), tt, [](const auto& a, double x) { return a.t < x; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double u = (tt - a.t) / (b.t - a.t);
  return a.pose.position + u * (b.pose.position - a.pose.position);
}

}  // namespace

RunResult run_walkthrough(const Scenario& s, const RunOptions& o) {
  const model::RobotDescription& robot = s.robot_description;
  const model::ToolDescription& tool = *s.tool_description;
  const model::Kinematics kin(robot, robot.flange_to_tool_mount() * tool.tcp);
  const Pose X_home = kin.fk(robot.home);
  const PaintingPath path(s.walkthrough.painting, X_home.position);
  const Vec3 handle_offset = X_home.orientation * (tool.tcp.inverse() * (tool.handle ? *tool.handle : tool.inertial.com));

  sim::HandBehaviour hand = s.operator_behaviour;
  if (hand.grasps.empty()) hand.grasps = {{0.2, path.duration()}};
  sim::Cell cell(robot, tool, s.cell, true, hand);
  const double period = 1.0 / s.controller_rate;
  WalkthroughProgram program(s, path, handle_offset, period);
  cell.add_controller(program);

  ProgressBar bar(s.name, o.progress);
  const auto t0 = std::chrono::steady_clock::now();
  const double expected = path.duration() * 2.5 + s.walkthrough.pause_time + 2.0;
  while (!program.done() && cell.time() < 4.0 * expected + 60.0) {
    cell.step();
    if (cell.steps() % 200 == 0) bar.update(std::min(1.0, cell.time() / expected));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish();

  // Playback against the taught path: geometric distance, and error at the matching taught time.
  std::vector<Vec3> taught_xyz;
  for (const auto& p : program.taught().samples()) taught_xyz.push_back(p.pose.position);
  PolylineDistance dist(taught_xyz);
  Accumulator path_err, timed_err;
  for (std::size_t i = 0; i < program.played_.size(); ++i) {
    path_err.add(dist(program.played_[i]));
    timed_err.add((program.played_[i] - taught_position_at(program.taught(), program.played_time_[i])).norm());
  }
  // The timed error is mostly the drive's delay: the TCP at t is where the set-point of
  // t - d put it. Derivation of d and of the limit: timed_error_budget() above.
  const TimedErrorBudget budget = timed_error_budget(s.cell.servo, program.played_speed_.rms());
  double lag = 0.0, lag_rms = timed_err.rms();
  if (program.playback_) {
    // The lag that explains the timed error best (0.05 ms steps up to 4 predicted delays):
    // TCP(t) against the taught position at taught_time(t_p - lag).
    for (double tau = 0.0; tau <= 4.0 * budget.delay + 1e-12; tau += 5e-5) {
      Accumulator a;
      for (std::size_t i = 0; i < program.played_.size(); ++i) {
        const double tt = program.playback_->taught_time(std::max(0.0, program.played_tp_[i] - tau));
        a.add((program.played_[i] - taught_position_at(program.taught(), tt)).norm());
      }
      if (a.rms() < lag_rms) lag_rms = a.rms(), lag = tau;
    }
  }

  RunResult r;
  r.scenario = s.name;
  const double sim_time = cell.time();
  r.metrics = {
      {"teach_intent_following_rms_mm", "teaching: handle to hand intent, RMS", 1e3 * program.follow_.rms(), "mm"},
      {"teach_peak_speed", "teaching: peak TCP speed", program.teach_speed_, "m/s"},
      {"taught_samples", "taught samples recorded", static_cast<double>(program.taught().size()), ""},
      {"playback_path_error_rms_mm", "playback: TCP distance from the taught path, RMS", 1e3 * path_err.rms(), "mm"},
      {"playback_path_error_max_mm", "playback: TCP distance from the taught path, max", 1e3 * path_err.peak, "mm"},
      {"playback_timed_error_rms_mm", "playback: TCP error at the matching taught time, RMS", 1e3 * timed_err.rms(), "mm"},
      {"playback_timed_error_limit_mm", "playback: limit of the timed error from the drive delay (RMS speed x delay + margin)", 1e3 * budget.limit, "mm"},
      {"playback_speed_rms", "playback: TCP speed, RMS", program.played_speed_.rms(), "m/s"},
      {"drive_delay_ms", "drive delay predicted from the servo (delay cycles + half a held period)", 1e3 * budget.delay, "ms"},
      {"playback_lag_ms", "playback: lag that best explains the timed error (fit)", 1e3 * lag, "ms"},
      {"playback_lag_corrected_error_rms_mm", "playback: timed error with that lag removed, RMS", 1e3 * lag_rms, "mm"},
      {"playback_peak_speed", "playback: peak TCP speed", program.play_speed_, "m/s"},
      {"playback_duration_s", "playback duration", program.playback_ ? program.playback_->duration() : 0.0, "s"},
      {"residual_force_rms_dynamic", "residual contact force, dynamic compensation, RMS", program.residual_.rms(), "N"},
      {"residual_force_peak_dynamic", "residual contact force, dynamic compensation, peak", program.residual_.peak, "N"},
      {"residual_force_rms_static", "residual contact force, static-only compensation, RMS", program.residual_static_.rms(), "N"},
      {"residual_force_rms_true_motion", "residual contact force, compensation fed the true motion, RMS", program.residual_true_.rms(), "N"},
      {"residual_force_peak_static", "residual contact force, static-only compensation, peak", program.residual_static_.peak, "N"},
      {"fault_events", "fault events while teaching", static_cast<double>(program.controller().event_count()), ""},
      {"sim_time_s", "simulated time", sim_time, "s"},
      {"wall_time_s", "wall-clock time", wall, "s"},
      {"real_time_factor", "real-time factor (sim time / wall time)", sim_time / std::max(wall, 1e-9), "x"},
  };
  const auto& c = s.checks;
  if (!program.playback_error_.empty())
    r.failed_checks.push_back("the taught path cannot be played back: " + program.playback_error_);
  else if (!program.done())
    r.failed_checks.push_back("the run did not reach the end of playback");
  if (1e3 * path_err.rms() > c.max_playback_error_mm)
    r.failed_checks.push_back(fmt::format("playback path error {:.3f} mm RMS > {:g} mm", 1e3 * path_err.rms(), c.max_playback_error_mm));
  if (timed_err.rms() > budget.limit)
    r.failed_checks.push_back(fmt::format(
        "playback timed error {:.3f} mm RMS > {:.3f} mm (RMS speed {:.2f} m/s x drive delay {:.2f} ms + margin)",
        1e3 * timed_err.rms(), 1e3 * budget.limit, program.played_speed_.rms(), 1e3 * budget.delay));
  if (program.playback_ && std::abs(lag - budget.delay) > budget.lag_tolerance)
    r.failed_checks.push_back(fmt::format("playback lags the taught timing by {:.2f} ms, the drive predicts {:.2f} ms (+- {:.2f} ms)",
                                          1e3 * lag, 1e3 * budget.delay, 1e3 * budget.lag_tolerance));
  if (program.residual_.rms() > c.max_residual_force_rms)
    r.failed_checks.push_back(fmt::format("residual force {:.3f} N RMS > {:g} N", program.residual_.rms(), c.max_residual_force_rms));
  if (program.residual_.peak > c.max_residual_force_peak)
    r.failed_checks.push_back(fmt::format("residual force peak {:.3f} N > {:g} N", program.residual_.peak, c.max_residual_force_peak));
  if (program.faults_ > 0) {
    const auto& wt = program.controller();
    std::string kinds;
    for (std::size_t i = 0; i < wt.stored_events() && i < 5; ++i)
      kinds += fmt::format("{}{} at {:.3f} s", i ? ", " : "", interaction::to_string(wt.event(i).event), wt.event(i).time);
    r.failed_checks.push_back(
        fmt::format("{} faulted control periods while teaching (first events: {}; first trip: {})", program.faults_,
                    kinds, program.first_trip_.empty() ? "none" : program.first_trip_));
  }

  r.folder = make_run_folder(o.runs_root, s.name);
  YAML::Emitter cfg;
  cfg << s.resolved();
  write_text_file(r.folder / "config.yaml", std::string("# resolved configuration of this run\n") + cfg.c_str() + "\n");
  write_text_file(r.folder / "model.xml", cell.mjcf());
  program.log().write_csv(r.folder / "signals.csv");
  program.taught().save(r.folder / "taught_path.csv");
  write_text_file(r.folder / "summary.json", r.to_json().dump(2) + "\n");

  const SignalLog& log = program.log();
  const auto t = log.values("t");
  auto col = [&](const char* name) { return log.values(name); };
  std::vector<double> ty, tz;
  for (const auto& x : taught_xyz) {
    ty.push_back(x.y());
    tz.push_back(x.z());
  }
  std::vector<double> py, pz;
  for (const auto& x : program.played_) {
    py.push_back(x.y());
    pz.push_back(x.z());
  }
  write_svg(r.folder / "paths.svg",
            render_svg_plot({"Painting path seen from the panel (world y-z)", "y [m]", "z [m]",
                             {{"taught (guided)", ty, tz}, {"played back", py, pz}}, {}}));
  const auto phase = col("phase");
  std::vector<std::pair<double, double>> playback_band;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (phase[i] == static_cast<double>(Phase::playback)) {
      if (playback_band.empty()) playback_band.push_back({t[i], t[i]});
      playback_band.back().second = t[i];
    }
  write_svg(r.folder / "teach_and_play.svg",
            render_svg_stack({{"TCP and hand intent (world y); shaded: playback", "time [s]", "y [m]",
                               {{"TCP", t, col("tcp_y")}, {"hand intent (handle)", t, col("intent_y")}}, playback_band},
                              {"TCP speed", "time [s]", "speed [m/s]", {{"|v|", t, col("speed")}}, playback_band},
                              {"Contact force estimate (world); during playback nobody touches", "time [s]", "force [N]",
                               {{"dynamic Fx", t, col("contact_fx")}, {"dynamic Fy", t, col("contact_fy")},
                                {"dynamic Fz", t, col("contact_fz")}, {"static-only Fy", t, col("static_fy")}},
                               playback_band}}));
  std::vector<Metric> table;
  for (const auto& m : r.metrics) table.push_back({m.label, m.value, m.unit});
  std::string text = s.description + "\n\nRobot: " + robot.description + "\nTool: " + tool.description;
  text += r.passed() ? "\n\nAll checks passed." : "\n\nFailed checks:";
  for (const auto& f : r.failed_checks) text += "\n- " + f;
  write_report_html(r.folder / "report.html",
                    render_report_html("Tandem run: " + s.name, table,
                                       {{"Run", text + "\n\nFiles: taught_path.csv (the recorded path), signals.csv, config.yaml, summary.json, model.xml.", {}},
                                        {"Paths", "The guided (taught) TCP path and its playback, seen from the panel.", {"paths.svg"}},
                                        {"Teaching and playback", "Teaching, pause with re-zeroing, then playback (shaded) with nobody touching the robot: the contact estimate there is the compensation's residual.", {"teach_and_play.svg"}}}));
  return r;
}

}  // namespace tandem::app
