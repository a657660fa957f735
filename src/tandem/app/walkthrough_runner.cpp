#include "tandem/app/walkthrough_runner.hpp"

#include <limits>
#include <memory>
#include <optional>
#include <cmath>

#include <fmt/format.h>

#include "tandem/app/controller_events.hpp"
#include "tandem/app/joint_columns.hpp"
#include "tandem/app/live_signals_tap.hpp"
#include "tandem/app/painting_path.hpp"
#include "tandem/app/polyline_distance.hpp"
#include "tandem/app/rms_accumulator.hpp"
#include "tandem/app/run_output.hpp"
#include "tandem/app/sim_run.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/app/timed_error_budget.hpp"
#include "tandem/app/walkthrough_painter.hpp"
#include "tandem/app/walkthrough_playback_error.hpp"
#include "tandem/app/walkthrough_stage.hpp"
#include "tandem/app/run_mcap.hpp"
#include "tandem/runtime/recorder.hpp"
#include "tandem/runtime/sim_rig.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::app {

namespace {

using Phase = WalkthroughPhase;

/// The simulated painter (walkthrough_painter.hpp) as a stage, told the program's phase.
class Painter : public runtime::Stage {
 public:
  Painter(const WalkthroughStage& w, const PaintingPath& path, const Vec3& handle_offset, runtime::SimPerson& person)
      : w_(w), painter_(path, handle_offset, person) {}
  const char* name() const noexcept override { return "painter"; }
  void update(runtime::Cycle& c) noexcept override { painter_.act(c.time, w_.branch()); }
  const Vec3& intent() const noexcept { return painter_.intent(); }

 private:
  const WalkthroughStage& w_;
  WalkthroughPainter painter_;
};

/// Ground truth against the program: following while teaching, speeds, the played TCP path,
/// the compensation's residual (also fed the true sensor motion), and the 200 Hz signals.
class WalkthroughTruth : public runtime::Stage {
 public:
  WalkthroughTruth(const WalkthroughStage& w, const Painter& painter, const PaintingPath& path,
                   const runtime::SimProbe& probe, double period, runtime::WorkerLane& lane, std::size_t log_rows,
                   int dof)
      : w_(w), painter_(painter), path_(path), probe_(probe), lane_(lane), speed_meter_(probe, period),
        reserve_(*this, period), log_(std::make_shared<runtime::Recorder>(columns(dof), log_rows)), dof_(dof) {}
  const char* name() const noexcept override { return "walkthrough_truth"; }

  /// The 200 Hz log's columns; the measured joint angles q_1..q_dof last (run.mcap's robot).
  static std::vector<std::string> columns(int dof) {
    std::vector<std::string> c = {"t", "phase", "tcp_x", "tcp_y", "tcp_z", "intent_x", "intent_y", "intent_z", "speed",
                                  "contact_fx", "contact_fy", "contact_fz", "static_fx", "static_fy", "static_fz",
                                  "spray", "status", "guiding"};
    append_joint_columns(c, dof);
    return c;
  }

  void update(runtime::Cycle& c) noexcept override {
    const double t = c.time;
    const double speed = speed_meter_.update();  // true TCP speed
    if (w_.branch() == Phase::teach) {
      // Following the intent: the handle against where the hand wants it, while guiding.
      if (w_.guiding() && t > path_.duration() * 0.05) follow_.add((probe_.handle_position() - painter_.intent()).norm());
      teach_speed_ = std::max(teach_speed_, speed);
    } else if (w_.branch() == Phase::approach) {
      if (reserve_.state() == runtime::Job::State::idle) lane_.post(reserve_);  // room for the played samples
    } else if (w_.branch() == Phase::playback) {
      // Diagnosis: the same compensation fed the true sensor motion of the previous sample.
      interaction::SensorMotion truth;
      probe_.true_sensor_motion(truth.acceleration, truth.angular_velocity, truth.angular_acceleration, truth.gravity);
      interaction::ContactEstimate ce;
      w_.contact_sensing().compensation().contact(c.measurement->ft, truth, ce, true);
      // Skip the first 0.2 s while the estimator settles after the rest.
      const double tp = w_.playback_time();
      if (tp > 0.2) {
        residual_true_.add(ce.raw.force.norm());
        residual_.add(w_.contact());
        residual_static_.add(w_.contact_static());
        play_speed_ = std::max(play_speed_, speed);
        played_.push_back(probe_.tcp_pose().position);
        played_time_.push_back(w_.playback()->taught_time(tp));
        played_tp_.push_back(tp);
        played_speed_.add(speed);
      }
    }
    if (k_++ % 5 == 0) {  // 200 Hz log
      const Vec3 x = probe_.tcp_pose().position, &in = painter_.intent(), &fc = w_.contact_force_W(),
                 &fs = w_.static_force_W();
      const double v[] = {t, static_cast<double>(w_.phase()), x.x(), x.y(), x.z(), in.x(), in.y(), in.z(),
                          speed, fc.x(), fc.y(), fc.z(), fs.x(), fs.y(), fs.z(),
                          path_.spray_on(t) ? 1.0 : 0.0, static_cast<double>(w_.status()), w_.guiding() ? 1.0 : 0.0};
      log_->add_row(v, std::size(v));
      set_joint_columns(*log_, std::size(v), c.measurement->q, dof_);
    }
  }
  const runtime::Recorder& log() const { return *log_; }
  std::shared_ptr<const runtime::Recorder> shared_log() const { return log_; }

  Accumulator follow_, residual_, residual_static_, residual_true_;
  double teach_speed_ = 0, play_speed_ = 0;
  std::vector<Vec3> played_;
  std::vector<double> played_time_, played_tp_;  // taught time, playback time (s)
  Accumulator played_speed_;                     // true TCP speed (m/s) at the played samples

 private:
  /// Makes room for the played samples once the playback's duration is known (worker lane).
  struct Reserve : runtime::Job {
    Reserve(WalkthroughTruth& m, double period) : m_(m), period_(period) {}
    void run() override {
      const auto n = static_cast<std::size_t>(m_.w_.playback()->duration() / period_) + 1024;
      m_.played_.reserve(n), m_.played_time_.reserve(n), m_.played_tp_.reserve(n);
    }
    WalkthroughTruth& m_;
    double period_;
  };
  const WalkthroughStage& w_;
  const Painter& painter_;
  const PaintingPath& path_;
  const runtime::SimProbe& probe_;
  runtime::WorkerLane& lane_;
  runtime::TcpSpeedMeter speed_meter_;
  Reserve reserve_;
  std::shared_ptr<runtime::Recorder> log_;
  int dof_;
  long k_ = 0;
};

}  // namespace

WalkthroughRun simulate_walkthrough(const Scenario& s, const RunOptions& o) {
  const model::RobotDescription& robot = s.robot_description;
  const model::ToolDescription& tool = *s.tool_description;
  const WalkthroughOperator op = walkthrough_operator(s);
  const PaintingPath& path = op.path;
  const Vec3& handle_offset = op.handle_offset;
  sim::Cell cell(robot, tool, s.cell, true, op.hand);
  const double period = 1.0 / s.controller_rate;
  const double expected = path.duration() * 2.5 + s.walkthrough.pause_time + 2.0;
  const double time_limit = 4.0 * expected + 60.0;

  // Wiring: the program, the simulated painter, the ground truth; the playback is built on the
  // worker lane (synchronous here, with its modelled latency).
  runtime::SimRig rig(cell, period, o.worker_latency_periods);
  WalkthroughStage program(s, path, period, rig.lane);
  Painter painter(program, path, handle_offset, rig.person);
  // Room for the 200 Hz log up to the time limit, so that recording never allocates.
  const auto log_rows = static_cast<std::size_t>(time_limit * s.controller_rate / 5.0) + 16;
  WalkthroughTruth truth(program, painter, path, rig.probe, period, rig.lane, log_rows,
                         static_cast<int>(robot.joints.size()));
  rig.add(o.stages_before).add(program).add(painter).add(truth).add(o.stages_after);
  const InteractionFields fields{};  // run.mcap's and --live's: the signals and the scene
  std::optional<LiveSignalsTap> live;
  if (o.live != nullptr) live.emplace(*o.live, s, truth.log(), fields);
  const runtime::SimRunStats stats =
      run_with_progress(rig, robot.home, s.name, o.progress, expected, std::numeric_limits<long>::max(),
                        [&] { return program.done() || !(cell.time() < time_limit); }, 200,
                        o.live ? o.live_pace : 0.0, o.live ? o.live_lateness : nullptr);
  const double wall = stats.wall_time;
  if (o.live && o.live_overruns) *o.live_overruns = stats.overruns;
  live.reset();  // after the loop's last row: sends the rows left

  // Playback against the taught path: geometric distance, and error at the matching taught time.
  std::vector<Vec3> taught_xyz;
  for (const auto& p : program.taught().samples()) taught_xyz.push_back(p.pose.position);
  // The timed error is mostly the drive's delay: the TCP at t is where the set-point of
  // t - d put it. Derivation of d and of the limit: timed_error_budget.hpp (docs/walkthrough.md).
  const TimedErrorBudget budget = timed_error_budget(s.cell.servo, truth.played_speed_.rms());
  const PlaybackErrors pe = playback_errors(program.taught(), program.playback(), truth.played_, truth.played_time_,
                                            truth.played_tp_, 4.0 * budget.delay);
  const Accumulator &path_err = pe.path, &timed_err = pe.timed;
  const double lag = pe.lag, lag_rms = pe.lag_rms;

  RunResult r;
  r.scenario = s.name;
  const double sim_time = cell.time();
  r.metrics = {
      {"teach_intent_following_rms_mm", "teaching: handle to hand intent, RMS", 1e3 * truth.follow_.rms(), "mm"},
      {"teach_peak_speed", "teaching: peak TCP speed", truth.teach_speed_, "m/s"},
      {"taught_samples", "taught samples recorded", static_cast<double>(program.taught().size()), ""},
      {"playback_path_error_rms_mm", "playback: TCP distance from the taught path, RMS", 1e3 * path_err.rms(), "mm"},
      {"playback_path_error_max_mm", "playback: TCP distance from the taught path, max", 1e3 * path_err.peak, "mm"},
      {"playback_timed_error_rms_mm", "playback: TCP error at the matching taught time, RMS", 1e3 * timed_err.rms(), "mm"},
      {"playback_timed_error_limit_mm", "playback: limit of the timed error from the drive delay (RMS speed x delay + margin)", 1e3 * budget.limit, "mm"},
      {"playback_speed_rms", "playback: TCP speed, RMS", truth.played_speed_.rms(), "m/s"},
      {"drive_delay_ms", "drive delay predicted from the servo (delay cycles + half a held period)", 1e3 * budget.delay, "ms"},
      {"playback_lag_ms", "playback: lag that best explains the timed error (fit)", 1e3 * lag, "ms"},
      {"playback_lag_corrected_error_rms_mm", "playback: timed error with that lag removed, RMS", 1e3 * lag_rms, "mm"},
      {"playback_peak_speed", "playback: peak TCP speed", truth.play_speed_, "m/s"},
      {"playback_duration_s", "playback duration", program.playback() ? program.playback()->duration() : 0.0, "s"},
      {"residual_force_rms_dynamic", "residual contact force, dynamic compensation, RMS", truth.residual_.rms(), "N"},
      {"residual_force_peak_dynamic", "residual contact force, dynamic compensation, peak", truth.residual_.peak, "N"},
      {"residual_force_rms_static", "residual contact force, static-only compensation, RMS", truth.residual_static_.rms(), "N"},
      {"residual_force_rms_true_motion", "residual contact force, compensation fed the true motion, RMS", truth.residual_true_.rms(), "N"},
      {"residual_force_peak_static", "residual contact force, static-only compensation, peak", truth.residual_static_.peak, "N"},
      {"fault_events", "fault events while teaching", static_cast<double>(program.controller().event_count()), ""},
      {"sim_time_s", "simulated time", sim_time, "s"},
      {"wall_time_s", "wall-clock time", wall, "s"},
      {"real_time_factor", "real-time factor (sim time / wall time)", sim_time / std::max(wall, 1e-9), "x"},
  };
  const auto& c = s.checks;
  if (!program.playback_error().empty())
    r.failed_checks.push_back("the taught path cannot be played back: " + program.playback_error());
  else if (!program.done())
    r.failed_checks.push_back("the run did not reach the end of playback");
  if (1e3 * path_err.rms() > c.max_playback_error_mm)
    r.failed_checks.push_back(fmt::format("playback path error {:.3f} mm RMS > {:g} mm", 1e3 * path_err.rms(), c.max_playback_error_mm));
  if (timed_err.rms() > budget.limit)
    r.failed_checks.push_back(fmt::format(
        "playback timed error {:.3f} mm RMS > {:.3f} mm (RMS speed {:.2f} m/s x drive delay {:.2f} ms + margin)",
        1e3 * timed_err.rms(), 1e3 * budget.limit, truth.played_speed_.rms(), 1e3 * budget.delay));
  if (program.playback() && std::abs(lag - budget.delay) > budget.lag_tolerance)
    r.failed_checks.push_back(fmt::format("playback lags the taught timing by {:.2f} ms, the drive predicts {:.2f} ms (+- {:.2f} ms)",
                                          1e3 * lag, 1e3 * budget.delay, 1e3 * budget.lag_tolerance));
  if (truth.residual_.rms() > c.max_residual_force_rms)
    r.failed_checks.push_back(fmt::format("residual force {:.3f} N RMS > {:g} N", truth.residual_.rms(), c.max_residual_force_rms));
  if (truth.residual_.peak > c.max_residual_force_peak)
    r.failed_checks.push_back(fmt::format("residual force peak {:.3f} N > {:g} N", truth.residual_.peak, c.max_residual_force_peak));
  if (program.faulted_periods() > 0) {
    r.failed_checks.push_back(
        fmt::format("{} faulted control periods while teaching (first events: {}; first trip: {})", program.faulted_periods(),
                    rig.events.first(kControllerFaultEvent, 5), program.first_trip().empty() ? "none" : program.first_trip()));
  }

  WalkthroughRun w;
  w.result = std::move(r);
  w.taught = program.taught();
  w.taught_xyz = std::move(taught_xyz);
  w.played = truth.played_;
  w.log = truth.shared_log();
  w.events = rig.events;
  w.model_xml = cell.mjcf();
  return w;
}

RunResult run_walkthrough(const Scenario& s, const RunOptions& o) {
  const WalkthroughRun w = simulate_walkthrough(s, o);
  RunResult r = w.result;
  const model::RobotDescription& robot = s.robot_description;
  const model::ToolDescription& tool = *s.tool_description;
  r.folder = start_run_folder(o, s, w.model_xml);
  w.log->write_csv(r.folder / "signals.csv");
  w.events.write_csv(r.folder / "events.csv");
  write_run_mcap(r.folder, s, {w.log.get(), &w.events, InteractionFields{}});
  w.taught.save(r.folder / "taught_path.csv");
  write_summary(r);

  const runtime::Recorder& log = *w.log;
  const auto t = log.values("t");
  auto col = [&](const char* name) { return log.values(name); };
  std::vector<double> ty, tz;
  for (const auto& x : w.taught_xyz) {
    ty.push_back(x.y());
    tz.push_back(x.z());
  }
  std::vector<double> py, pz;
  for (const auto& x : w.played) {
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
  write_run_report(r, s.description + "\n\nRobot: " + robot.description + "\nTool: " + tool.description,
                   "Files: taught_path.csv (the recorded path), signals.csv, events.csv (the controller's faults), run.mcap (Foxglove/Lichtblick), config.yaml, summary.json, model.xml.",
                   {{"Paths", "The guided (taught) TCP path and its playback, seen from the panel.", {"paths.svg"}},
                    {"Teaching and playback", "Teaching, pause with re-zeroing, then playback (shaded) with nobody touching the robot: the contact estimate there is the compensation's residual.", {"teach_and_play.svg"}}});
  return r;
}

}  // namespace tandem::app
