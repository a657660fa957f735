#include "tandem/app/walkthrough_rsi.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "tandem/app/run_output.hpp"
#include "tandem/app/walkthrough_playback_error.hpp"
#include "tandem/app/walkthrough_stage.hpp"
#include "tandem/model/kinematics.hpp"
#include "tandem/runtime/realtime_executor.hpp"
#include "tandem/runtime/recorder.hpp"
#include "tandem/runtime/rsi_driver.hpp"
#include "tandem/runtime/supervisor.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::app {

namespace {
namespace wt_rsi {  // unique names: app/ is built as a unity build

/// What Tandem can tell from the measurements alone: the measured TCP (forward kinematics of
/// the driver's joints) while teaching and playing back, the driver's faults, and when the
/// program is done. Runs after the program, on the executor's thread; preallocated. It also
/// tells the supervisor the next period's policy: the enabling switch is needed while teaching
/// (hand guiding) and not for the pause, the approach and the playback (autonomous motion).
class MeasuredWalkthrough : public runtime::Stage {
 public:
  MeasuredWalkthrough(const WalkthroughStage& w, runtime::Supervisor& supervisor,
                      const model::Kinematics& kin, double period, std::size_t rows,
                      std::size_t log_rows)
      : w_(w), supervisor_(supervisor), kin_(kin), period_(period), log_(columns(), log_rows) {
    played_.reserve(rows), played_time_.reserve(rows), played_tp_.reserve(rows);
  }
  const char* name() const noexcept override { return "walkthrough_measured"; }
  static std::vector<std::string> columns() {
    return {"t",       "phase",    "tcp_x", "tcp_y", "tcp_z", "speed",
            "guiding", "enabling", "ft_fx", "ft_fy", "ft_fz", "supervisor_mode"};
  }

  void update(runtime::Cycle& c) noexcept override {
    if (done()) {
      // The program is over: end RSI where the robot is (<Stop>1), a normal end for the
      // controller; what its silence then causes is no fault of the run.
      c.command->stop = true;
      return;
    }
    if (c.read_status != Status::ok) {
      const auto k = static_cast<std::size_t>(c.fault);
      if (k < fault_counts_.size()) ++fault_counts_[k];
      // The controller stopped sending: it stopped the motion (late answers, a fault).
      if (c.fault == runtime::DriverFault::timeout && fatal_.load(std::memory_order_relaxed) < 0) {
        fatal_time_ = c.time;
        fatal_.store(static_cast<int>(c.fault), std::memory_order_release);
      }
    }
    const runtime::DriverMeasurement& m = *c.measurement;
    const Vec3 x = kin_.fk(m.q).position;  // measured TCP, world
    const double speed = have_last_ ? (x - last_).norm() / period_ : 0.0;
    last_ = x, have_last_ = true;
    if (w_.branch() == WalkthroughPhase::teach) {
      teach_speed_ = std::max(teach_speed_, speed);
    } else if (w_.branch() == WalkthroughPhase::playback) {
      const double tp = w_.playback_time();
      if (tp > 0.2 &&
          played_.size() < played_.capacity()) {  // as the in-process run: after the rest
        play_speed_ = std::max(play_speed_, speed);
        played_.push_back(x);
        played_time_.push_back(w_.playback()->taught_time(tp));
        played_tp_.push_back(tp);
        played_speed_.add(speed);
      }
    }
    const double v[] = {c.time,
                        static_cast<double>(w_.phase()),
                        x.x(),
                        x.y(),
                        x.z(),
                        speed,
                        w_.guiding() ? 1.0 : 0.0,
                        m.enabling ? 1.0 : 0.0,
                        m.ft.force.x(),
                        m.ft.force.y(),
                        m.ft.force.z(),
                        static_cast<double>(supervisor_.mode())};
    log_.add_row(v, std::size(v));
    if (supervisor_.mode() != runtime::SupervisorMode::ok) ++held_periods_;
    supervisor_.require_enabling(w_.phase() == WalkthroughPhase::teach);
    periods_ = c.index + 1;
    if (w_.done()) done_.store(true, std::memory_order_release);
  }

  bool done() const noexcept { return done_.load(std::memory_order_acquire); }
  /// -1, or the DriverFault that ended the run.
  int fatal() const noexcept { return fatal_.load(std::memory_order_acquire); }

  // Read after the executor stopped.
  runtime::Recorder& log() { return log_; }
  std::array<std::uint64_t, 16> fault_counts_{};
  double fatal_time_ = 0, teach_speed_ = 0, play_speed_ = 0;
  std::int64_t periods_ = 0, held_periods_ = 0;
  std::vector<Vec3> played_;
  std::vector<double> played_time_, played_tp_;
  Accumulator played_speed_;

 private:
  const WalkthroughStage& w_;
  runtime::Supervisor& supervisor_;
  const model::Kinematics& kin_;
  double period_;
  runtime::Recorder log_;
  Vec3 last_{Vec3::Zero()};
  bool have_last_ = false;
  std::atomic<bool> done_{false};
  std::atomic<int> fatal_{-1};
};

}  // namespace wt_rsi
}  // namespace

RunResult run_walkthrough_rsi(const Scenario& s, const RunOptions& o) {
  const model::RobotDescription& robot = s.robot_description;
  const model::ToolDescription& tool = *s.tool_description;
  const model::Kinematics kin(robot, robot.flange_to_tool_mount() * tool.tcp);
  const WalkthroughOperator op = walkthrough_operator(s);  // the program needs the path's timing

  // cell.runtime.rsi, with the controller's address and our port from --robot.
  runtime::RsiDriverParams dp = s.runtime.rsi;
  dp.robot_address = o.driver.robot.host;
  dp.port = o.driver.robot.port;
  // Left at its default, the local address follows the robot's: loopback or all interfaces
  // (127.0.0.1 cannot receive from another machine).
  if (dp.bind_address == runtime::RsiDriverParams{}.bind_address)
    dp.bind_address = o.driver.robot.host.rfind("127.", 0) == 0 ? "127.0.0.1" : "0.0.0.0";
  dp.dof = robot.dof();
  runtime::RsiDriver driver(dp);
  // Every period-dependent parameter at the controller's period (RSI: 4 ms), not controller_rate.
  const double period = driver.info().period;
  const double expected = op.path.duration() * 2.5 + s.walkthrough.pause_time + 2.0;
  const double time_limit = 4.0 * expected + 60.0;
  const auto rows = static_cast<std::size_t>(time_limit / period) + 16;

  runtime::WorkerLane lane(runtime::WorkerLane::Mode::thread, 4);
  WalkthroughStage program(s, op.path, period, lane);
  // The playback job belongs to `program`: join the worker before `program` goes, also when
  // the run ends by an exception.
  struct LaneStop {
    runtime::WorkerLane& lane;
    ~LaneStop() { lane.stop(); }
  } lane_stop{lane};
  // The supervisor holds the command on a driver fault (NaN, stale stamps, a run of late
  // packets, the e-stop) and, while teaching, without the enabling switch; it limits every
  // q_set step to the robot's joint speeds.
  runtime::SupervisorParams sp = s.runtime.supervisor;
  sp.velocity_limit = robot.velocity_limits();
  runtime::Supervisor supervisor(sp);
  program.follow(supervisor);
  // signals.csv is written while the robot moves (a writer thread drains a 16 s ring), so a run
  // that ends in a fault keeps its signals up to the fault.
  const std::filesystem::path folder = start_run_folder(o, s);
  constexpr std::size_t kLogRing = 4096;
  wt_rsi::MeasuredWalkthrough measured(program, supervisor, kin, period, rows, kLogRing);
  runtime::Pipeline pipeline;
  for (runtime::Stage* st : o.stages_before) pipeline.add(*st);
  pipeline.add(supervisor);
  pipeline.add(program);
  pipeline.add(measured);
  for (runtime::Stage* st : o.stages_after) pipeline.add(*st);
  pipeline.add(supervisor.output_stage());  // last: nothing after it may bypass the hold
  runtime::RealtimeExecutorParams ep = s.runtime.executor;
  // The controller enforces the answer deadline itself (its late limit); by default our
  // watchdog stops only when packets stop for as long as the driver's timeout.
  if (ep.watchdog_margin == 0.0) ep.watchdog_margin = dp.timeout;
  runtime::RealtimeExecutor executor(driver, pipeline, ep);
  executor.add_recorder(measured.log(), folder / "signals.csv");

  const auto t0 = std::chrono::steady_clock::now();
  executor.start(robot.home);  // waits for the controller's first <Rob> (runtime_error if none)
  if (o.progress && !executor.setup().fifo)
    std::cerr
        << "note: the RSI loop runs without SCHED_FIFO (tandem rt-check says how to allow it)\n";
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  while (!measured.done() && measured.fatal() < 0 && !executor.watchdog_tripped() &&
         wall() < time_limit)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  executor.stop();  // answers the last packet with <Stop>: the controller ends the motion there
  executor.events().write_csv(folder / "events.csv");  // before a fault ends the run below
  const double wall_s = wall();

  if (measured.fatal() >= 0)
    throw std::runtime_error(fmt::format(
        "driver rsi: fault {} at {:.3f} s: no <Rob> for {:g} s, the controller stopped the motion "
        "(signals and events up to it: {})",
        runtime::to_string(static_cast<runtime::DriverFault>(measured.fatal())),
        measured.fatal_time_, dp.timeout, folder.string()));
  if (executor.watchdog_tripped())
    throw std::runtime_error(
        fmt::format("driver rsi: watchdog stop: a <Rob> came more than {:g} s late (signals and "
                    "events up to it: {})", dp.timeout, folder.string()));

  const PlaybackErrors pe = playback_errors(program.taught(), program.playback(), measured.played_,
                                            measured.played_time_, measured.played_tp_, 0.1);
  const auto& k = driver.counters();
  const double run_time = static_cast<double>(measured.periods_) * period;
  RunResult r;
  r.scenario = s.name;
  r.metrics = {
      {"teach_peak_speed", "teaching: peak TCP speed (measured)", measured.teach_speed_, "m/s"},
      {"taught_samples", "taught samples recorded", static_cast<double>(program.taught().size()),
       ""},
      {"playback_path_error_rms_mm", "playback: measured TCP distance from the taught path, RMS",
       1e3 * pe.path.rms(), "mm"},
      {"playback_path_error_max_mm", "playback: measured TCP distance from the taught path, max",
       1e3 * pe.path.peak, "mm"},
      {"playback_timed_error_rms_mm",
       "playback: measured TCP error at the matching taught time, RMS", 1e3 * pe.timed.rms(), "mm"},
      {"playback_speed_rms", "playback: TCP speed, RMS (measured)", measured.played_speed_.rms(),
       "m/s"},
      {"playback_lag_ms", "playback: lag that best explains the timed error (fit)", 1e3 * pe.lag,
       "ms"},
      {"playback_lag_corrected_error_rms_mm", "playback: timed error with that lag removed, RMS",
       1e3 * pe.lag_rms, "mm"},
      {"playback_peak_speed", "playback: peak TCP speed (measured)", measured.play_speed_, "m/s"},
      {"playback_duration_s", "playback duration",
       program.playback() ? program.playback()->duration() : 0.0, "s"},
      {"fault_events", "fault events while teaching",
       static_cast<double>(program.controller().event_count()), ""},
      {"rsi_period_ms", "RSI period (the controller's)", 1e3 * period, "ms"},
      {"rsi_packets", "RSI: <Rob> received", static_cast<double>(k.packets), ""},
      {"rsi_late_packets", "RSI: packets answered late or not at all",
       static_cast<double>(k.late_packets), ""},
      {"rsi_skipped_ipoc", "RSI: cycles lost (IPOC skipped)", static_cast<double>(k.skipped_ipoc),
       ""},
      {"rsi_malformed", "RSI: malformed datagrams",
       static_cast<double>(k.malformed + k.wrong_joint_count), ""},
      {"overruns", "executor overruns", static_cast<double>(executor.overruns()), ""},
      {"supervisor_held_periods", "periods the supervisor held the command (no switch while teaching, faults)",
       static_cast<double>(measured.held_periods_), ""},
      {"supervisor_held_motion_periods", "approach and playback periods held (their clock stopped)",
       static_cast<double>(program.held_periods()), ""},
      {"supervisor_late_reads", "late or lost packets with fresh data, used",
       static_cast<double>(supervisor.late_or_lost_reads()), ""},
      {"events", "runtime events (faults start/clear, resumes, overruns)",
       static_cast<double>(executor.events().size()), ""},
      {"run_time_s", "run time (periods x period)", run_time, "s"},
      {"wall_time_s", "wall-clock time", wall_s, "s"},
  };
  if (!program.playback_error().empty())
    r.failed_checks.push_back("the taught path cannot be played back: " + program.playback_error());
  else if (!program.done())
    r.failed_checks.push_back("the run did not reach the end of playback");
  if (1e3 * pe.path.rms() > s.checks.max_playback_error_mm)
    r.failed_checks.push_back(fmt::format("playback path error {:.3f} mm RMS > {:g} mm",
                                          1e3 * pe.path.rms(), s.checks.max_playback_error_mm));
  if (program.faulted_periods() > 0)
    r.failed_checks.push_back(fmt::format(
        "{} faulted control periods while teaching (first trip: {})", program.faulted_periods(),
        program.first_trip().empty() ? "none" : program.first_trip()));

  r.folder = folder;
  if (measured.log().dropped() > 0)
    r.failed_checks.push_back(fmt::format("{} signal rows dropped: the CSV writer fell behind",
                                          measured.log().dropped()));
  program.taught().save(r.folder / "taught_path.csv");
  write_summary(r);
  write_run_report(
      r,
      s.description + "\n\nThrough KUKA RSI at " + fmt::format("{:g}", 1e3 * period) +
          " ms: the metrics are from the measured joints (no ground truth on this side).",
      "Files: taught_path.csv (the recorded path), signals.csv (measured; supervisor_mode 0 ok, 1 "
      "holding, 2 stopped), events.csv (driver and controller faults, resumes, overruns), config.yaml, summary.json.",
      {});
  return r;
}

WalkthroughFakeCell::WalkthroughFakeCell(const Scenario& s,
                                         const runtime::RsiFakeControllerParams& p)
    : op_(walkthrough_operator(s)),
      pending_(std::make_unique<sim::Cell>(s.robot_description, *s.tool_description, s.cell, true,
                                           op_.hand)),
      cell_(*pending_),
      person_(cell_),
      painter_(op_.path, op_.handle_offset, person_),
      controller_(s.robot_description, s.robot_description.home, p, std::move(pending_), this) {}

void WalkthroughFakeCell::before_step(sim::Cell& cell) noexcept {
  // No program state crosses the socket: the painter goes by the time since the first answer.
  const double t = cell.time();
  painter_.act(t, painter_.phase_by_time(t));
}

}  // namespace tandem::app
