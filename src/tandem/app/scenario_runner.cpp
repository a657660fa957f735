#include "tandem/app/scenario_runner.hpp"

#include <cmath>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "tandem/app/cell_assembly_runner.hpp"
#include "tandem/app/coaching_runner.hpp"
#include "tandem/app/excitation_runner.hpp"
#include "tandem/app/guiding_runner.hpp"
#include "tandem/app/live_signals_tap.hpp"
#include "tandem/app/prediction_loop_runner.hpp"
#include "tandem/app/report_html.hpp"
#include "tandem/app/run_mcap.hpp"
#include "tandem/app/run_output.hpp"
#include "tandem/app/safety_runner.hpp"
#include "tandem/app/scheduling_runner.hpp"
#include "tandem/app/sim_run.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/app/tracking_controller.hpp"
#include "tandem/app/walkthrough_rsi.hpp"
#include "tandem/app/walkthrough_runner.hpp"
#include "tandem/core/so3.hpp"
#include "tandem/runtime/recorder.hpp"
#include "tandem/runtime/sim_rig.hpp"

namespace tandem::app {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

/// The simulated operator: the hand intent rides on the handle along the reference, plus the
/// scenario's push profile.
class OperatorIntent : public runtime::Stage {
 public:
  OperatorIntent(const TrackingController& tc, runtime::SimPerson& person, const Vec3& p_tcp_handle,
                 const sim::PiecewiseLinear3& push)
      : tc_(tc), person_(person), p_tcp_handle_(p_tcp_handle), push_(push) {}
  const char* name() const noexcept override { return "operator_intent"; }
  void update(runtime::Cycle& c) noexcept override {
    const ReferencePoint& ref = tc_.last_reference();
    person_.set_hand_intent(ref.pose * p_tcp_handle_ + push_(c.time), ref.velocity + push_.rate(c.time));
  }

 private:
  const TrackingController& tc_;
  runtime::SimPerson& person_;
  Vec3 p_tcp_handle_;
  const sim::PiecewiseLinear3& push_;
};

/// The recorder tap after the tracking controller: the run's metrics at every period (so no
/// peak is missed between logged rows) and a row of signals at the record rate.
class TrackingMetrics : public runtime::Stage {
 public:
  TrackingMetrics(const TrackingController& tc, const runtime::SimProbe& probe, long record_every,
                  std::size_t rows, int dof)
      : tc_(tc), probe_(probe), every_(record_every), dof_(dof), log_(columns(dof), rows) {}
  const char* name() const noexcept override { return "tracking_metrics"; }

  void update(runtime::Cycle& cy) noexcept override {
    const Pose& ref = tc_.last_reference().pose;
    const Pose X = probe_.tcp_pose();
    const double e = (X.position - ref.position).norm();
    const double eo = orientation_error(ref.orientation, X.orientation).norm();
    sum_e2_ += e * e;
    max_e_ = std::max(max_e_, e);
    max_eo_ = std::max(max_eo_, eo);
    const JointVec& q = cy.measurement->q;
    max_joint_err_ = std::max(max_joint_err_, (tc_.last_command() - q).cwiseAbs().maxCoeff());
    const Wrench& ft = cy.measurement->ft;
    max_ft_force_ = std::max(max_ft_force_, ft.force.norm());
    max_ft_torque_ = std::max(max_ft_torque_, ft.torque.norm());
    const double hand = probe_.hand_force_on_handle().norm();
    if (probe_.grasping()) {
      sum_hand_ += hand;
      max_hand_ = std::max(max_hand_, hand);
      ++grasp_ticks_;
    }
    if (probe_.servo_saturated()) ++saturated_ticks_;
    ++ticks_;
    if ((ticks_ - 1) % every_ != 0) return;

    log_.new_row();
    std::size_t c = 0;
    log_.set(c++, cy.time);
    for (int k = 0; k < 3; ++k) log_.set(c++, ref.position[k]);
    for (int k = 0; k < 3; ++k) log_.set(c++, X.position[k]);
    log_.set(c++, 1e3 * e);
    log_.set(c++, kRadToDeg * eo);
    for (int i = 0; i < dof_; ++i) log_.set(c++, tc_.last_command()[i]);
    for (int i = 0; i < dof_; ++i) log_.set(c++, q[i]);
    for (int k = 0; k < 3; ++k) log_.set(c++, ft.force[k]);
    for (int k = 0; k < 3; ++k) log_.set(c++, ft.torque[k]);
    const Vec3 hf = probe_.hand_force_on_handle();
    for (int k = 0; k < 3; ++k) log_.set(c++, hf[k]);
    log_.set(c++, probe_.grasping() ? 1.0 : 0.0);
    log_.set(c++, probe_.has_hand() ? probe_.hand_behaviour().arm_stiffness(cy.time) : 0.0);
    log_.set(c++, probe_.servo_saturated() ? 1.0 : 0.0);
  }

  static std::vector<std::string> columns(int dof) {
    std::vector<std::string> c = {"t",     "ref_x",        "ref_y",
                                  "ref_z", "tcp_x",        "tcp_y",
                                  "tcp_z", "tcp_error_mm", "orientation_error_deg"};
    for (int i = 0; i < dof; ++i) c.push_back(fmt::format("q_cmd_{}", i + 1));
    for (int i = 0; i < dof; ++i) c.push_back(fmt::format("q_{}", i + 1));
    for (const char* s : {"ft_fx", "ft_fy", "ft_fz", "ft_tx", "ft_ty", "ft_tz", "hand_fx",
                          "hand_fy", "hand_fz", "grasping", "arm_stiffness", "servo_saturated"})
      c.push_back(s);
    return c;
  }

  const runtime::Recorder& log() const { return log_; }
  double rms_error() const {
    return ticks_ ? std::sqrt(sum_e2_ / static_cast<double>(ticks_)) : 0.0;
  }
  double max_error() const { return max_e_; }
  double max_orientation_error() const { return max_eo_; }
  double max_joint_error() const { return max_joint_err_; }
  double max_ft_force() const { return max_ft_force_; }
  double max_ft_torque() const { return max_ft_torque_; }
  double mean_hand_force() const {
    return grasp_ticks_ ? sum_hand_ / static_cast<double>(grasp_ticks_) : 0.0;
  }
  double max_hand_force() const { return max_hand_; }
  double saturated_fraction() const {
    return ticks_ ? static_cast<double>(saturated_ticks_) / static_cast<double>(ticks_) : 0.0;
  }

 private:
  const TrackingController& tc_;
  const runtime::SimProbe& probe_;
  long every_;
  int dof_;
  runtime::Recorder log_;
  long ticks_ = 0, grasp_ticks_ = 0, saturated_ticks_ = 0;
  double sum_e2_ = 0, max_e_ = 0, max_eo_ = 0, max_joint_err_ = 0, max_ft_force_ = 0,
         max_ft_torque_ = 0, sum_hand_ = 0, max_hand_ = 0;
};

std::vector<std::pair<double, double>> grasp_bands(const Scenario& s) {
  return s.operator_enabled ? s.operator_behaviour.grasps
                            : std::vector<std::pair<double, double>>{};
}

void write_plots(const Scenario& s, const runtime::Recorder& log, const std::filesystem::path& dir,
                 int dof) {
  const auto t = log.values("t");
  auto series = [&](const std::string& col, const std::string& label, double scale = 1.0) {
    auto v = log.values(col);
    for (double& x : v) x *= scale;
    return Series{label, t, v};
  };
  const auto bands = grasp_bands(s);
  std::vector<PlotSpec> cart;
  for (const char* ax : {"x", "y", "z"}) {
    cart.push_back({fmt::format("TCP {} (world frame)", ax),
                    "time [s]",
                    fmt::format("{} [m]", ax),
                    {series(fmt::format("ref_{}", ax), "reference"),
                     series(fmt::format("tcp_{}", ax), "actual")},
                    bands});
  }
  cart.push_back({"TCP tracking error",
                  "time [s]",
                  "error",
                  {series("tcp_error_mm", "position [mm]"),
                   series("orientation_error_deg", "orientation [deg]")},
                  bands});
  write_svg(dir / "cartesian_tracking.svg", render_svg_stack(cart));

  PlotSpec joints{
      "Joint tracking error: set-point minus measured", "time [s]", "error [mrad]", {}, bands};
  for (int i = 0; i < dof; ++i) {
    const auto c = log.values(fmt::format("q_cmd_{}", i + 1));
    auto q = log.values(fmt::format("q_{}", i + 1));
    for (std::size_t k = 0; k < q.size(); ++k) q[k] = 1e3 * (c[k] - q[k]);
    joints.series.push_back({fmt::format("joint {}", i + 1), t, q});
  }
  write_svg(dir / "joint_tracking.svg", render_svg_plot(joints));

  std::vector<PlotSpec> ft = {
      {"F/T sensor force (sensor frame; load on the sensor)",
       "time [s]",
       "force [N]",
       {series("ft_fx", "Fx"), series("ft_fy", "Fy"), series("ft_fz", "Fz")},
       bands},
      {"F/T sensor torque (sensor frame)",
       "time [s]",
       "torque [N·m]",
       {series("ft_tx", "Tx"), series("ft_ty", "Ty"), series("ft_tz", "Tz")},
       bands},
      {"Operator hand force on the handle (world frame, ground truth)",
       "time [s]",
       "force [N]",
       {series("hand_fx", "Fx"), series("hand_fy", "Fy"), series("hand_fz", "Fz")},
       bands},
      {"Operator arm stiffness",
       "time [s]",
       "stiffness [N/m]",
       {series("arm_stiffness", "K_arm")},
       bands}};
  write_svg(dir / "ft_and_operator.svg", render_svg_stack(ft));
}

}  // namespace

double RunResult::metric(const std::string& key) const {
  for (const auto& m : metrics)
    if (m.key == key) return m.value;
  throw std::out_of_range("no metric " + key);
}

nlohmann::json RunResult::to_json() const {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["run_folder"] = folder.string();
  j["passed"] = passed();
  j["failed_checks"] = failed_checks;
  nlohmann::json m = nlohmann::json::object();
  for (const auto& v : metrics)
    m[v.key] = std::isfinite(v.value) ? nlohmann::json(v.value) : nlohmann::json();
  j["metrics"] = m;
  nlohmann::json units = nlohmann::json::object();
  for (const auto& v : metrics) units[v.key] = v.unit;
  j["units"] = units;
  return j;
}

Scenario with_options(Scenario s, const RunOptions& o) {
  if (o.seed) {
    if (*o.seed < 0)
      throw ConfigError("--seed", "seed", std::to_string(*o.seed), "a non-negative integer");
    s.cell.seed = *o.seed;
  }
  if (o.duration) {
    if (!(*o.duration >= 2 * s.trajectory.ramp_time && *o.duration <= 3600))
      throw ConfigError("--duration", "duration", fmt::format("{:g}", *o.duration),
                        fmt::format("a time in [{:g}, 3600] s (twice the ramp time at least)",
                                    2 * s.trajectory.ramp_time));
    s.duration = *o.duration;
  }
  if ((o.configurations || o.people) && s.type != "prediction_loop")
    throw ConfigError("--configs/--people", "type", s.type, "a prediction_loop scenario");
  if (o.configurations)
    s.prediction_loop.configurations = parse_configurations(*o.configurations, "--configs");
  if (o.people) {
    if (*o.people < 1 || *o.people > 1000)
      throw ConfigError("--people", "people", std::to_string(*o.people), "1..1000");
    s.prediction_loop.people = *o.people;
    s.prediction_loop.tuned_people = std::min(s.prediction_loop.tuned_people, *o.people);
  }
  return s;
}

RunResult run_scenario(const Scenario& s, const RunOptions& o) {
  if (o.driver.kind == DriverKind::rsi) {
    // Through a real controller only the programs that see the robot through the driver alone.
    if (s.type == "walkthrough") return run_walkthrough_rsi(s, o);
    throw ConfigError::file_problem("--driver", fmt::format("driver rsi: scenario type {} runs in simulation only (rsi: walkthrough)", s.type));
  }
  if (s.type == "walkthrough") return run_walkthrough(s, o);
  if (s.type == "tool_excitation") return run_excitation(s, o);
  if (s.type == "guiding") return run_guiding(s, o);
  if (s.type == "scheduling") return run_scheduling(s, o);
  if (s.type == "safety") return run_safety(s, o);
  if (s.type == "prediction_loop") return run_prediction_loop(s, o);
  if (s.type == "coaching") return run_coaching(s, o);
  if (s.type == "cell_assembly") return run_cell_assembly(s, o);
  const model::RobotDescription& robot = s.robot_description;
  const Pose X_flange_tcp =
      robot.flange_to_tool_mount() * (s.tool_description ? s.tool_description->tcp : Pose());
  // Handle point in the TCP frame (the tool's COM when it has no handle).
  Vec3 p_tcp_handle = Vec3::Zero();
  if (s.tool_description) {
    const auto& tool = *s.tool_description;
    p_tcp_handle = tool.tcp.inverse() * (tool.handle ? *tool.handle : tool.inertial.com);
  }

  sim::Cell cell(robot, s.tool_description, s.cell, s.operator_enabled, s.operator_behaviour);
  const model::Kinematics kin(robot, X_flange_tcp);
  const LissajousReference reference(s.trajectory, kin.fk(robot.home), s.duration);
  const double period = 1.0 / s.controller_rate;
  const long every = std::max(1L, std::lround(s.controller_rate / s.record_rate));
  const auto rows =
      static_cast<std::size_t>(s.duration * s.controller_rate / static_cast<double>(every)) + 2;

  // Wiring, in the order the stages run each period.
  runtime::SimRig rig(cell, period);
  TrackingController tracker(robot, X_flange_tcp, reference);
  OperatorIntent intent(tracker, rig.person, p_tcp_handle, s.operator_push);
  TrackingMetrics recorder(tracker, rig.probe, every, rows, robot.dof());
  rig.add(o.stages_before).add(tracker).add(intent).add(recorder).add(o.stages_after);
  const InteractionFields fields{{{"stiffness", "arm_stiffness"}}, {}};  // run.mcap's and --live's
  std::optional<LiveSignalsTap> live;
  if (o.live != nullptr) live.emplace(*o.live, s, recorder.log(), fields);
  const runtime::SimRunStats stats =
      run_with_progress(rig, robot.home, s.name, o.progress, s.duration, std::lround(s.duration / cell.physics_dt()), {},
                        200, o.live ? o.live_pace : 0.0, o.live ? o.live_lateness : nullptr);
  const double wall = stats.wall_time;
  if (o.live && o.live_overruns) *o.live_overruns = stats.overruns;
  live.reset();  // after the loop's last row: sends the rows left

  RunResult r;
  r.scenario = s.name;
  const double rtf = s.duration / std::max(wall, 1e-9);
  r.metrics = {
      {"tcp_error_rms_mm", "TCP position error, RMS", 1e3 * recorder.rms_error(), "mm"},
      {"tcp_error_max_mm", "TCP position error, max", 1e3 * recorder.max_error(), "mm"},
      {"orientation_error_max_deg", "TCP orientation error, max",
       kRadToDeg * recorder.max_orientation_error(), "deg"},
      {"joint_error_max_mrad", "joint set-point - measured, max", 1e3 * recorder.max_joint_error(),
       "mrad"},
      {"hand_force_mean_n", "hand force while grasping, mean", recorder.mean_hand_force(), "N"},
      {"hand_force_max_n", "hand force while grasping, max", recorder.max_hand_force(), "N"},
      {"ft_force_max_n", "F/T force reading, max |F|", recorder.max_ft_force(), "N"},
      {"ft_torque_max_nm", "F/T torque reading, max |T|", recorder.max_ft_torque(), "N·m"},
      {"servo_saturation_fraction", "servo torque saturated (fraction of ticks)",
       recorder.saturated_fraction(), ""},
      {"ik_failures", "IK failures", static_cast<double>(tracker.ik_failures()), ""},
      {"sim_time_s", "simulated time", s.duration, "s"},
      {"wall_time_s", "wall-clock time", wall, "s"},
      {"real_time_factor", "real-time factor (sim time / wall time)", rtf, "x"},
  };
  if (r.metric("tcp_error_max_mm") > s.checks.max_tcp_error_mm)
    r.failed_checks.push_back(fmt::format("TCP error {:.3f} mm > checks.max_tcp_error_mm {:g} mm",
                                          r.metric("tcp_error_max_mm"), s.checks.max_tcp_error_mm));
  if (s.checks.min_real_time_factor > 0 && rtf < s.checks.min_real_time_factor)
    r.failed_checks.push_back(
        fmt::format("real-time factor {:.1f} < checks.min_real_time_factor {:g}", rtf,
                    s.checks.min_real_time_factor));
  if (tracker.ik_failures() > 0)
    r.failed_checks.push_back(
        fmt::format("{} IK failures: the reference leaves the workspace", tracker.ik_failures()));

  // The folder is made only now: a run that never started leaves nothing behind.
  r.folder = start_run_folder(o, s, cell.mjcf());
  recorder.log().write_csv(r.folder / "signals.csv");
  rig.events.write_csv(r.folder / "events.csv");
  write_run_mcap(r.folder, s, {&recorder.log(), &rig.events, fields});
  write_plots(s, recorder.log(), r.folder, robot.dof());
  write_summary(r);
  write_run_report(r,
                   s.description + "\n\nRobot: " + robot.description +
                       "\nTool: " + (s.tool_description ? s.tool_description->description : "none"),
                   "Files: config.yaml (resolved configuration), signals.csv, events.csv, run.mcap (Foxglove/Lichtblick), summary.json, "
                   "model.xml (open it in MuJoCo's simulate to look at the cell).",
                   {{"Cartesian tracking",
                     "Reference and actual TCP position; shaded: operator grasping.",
                     {"cartesian_tracking.svg"}},
                    {"Joint tracking",
                     "Joint set-point sent to the drive minus the measured joint position.",
                     {"joint_tracking.svg"}},
                    {"Force/torque and operator",
                     "F/T reading (with noise, bias and drift) and the true hand force.",
                     {"ft_and_operator.svg"}}});
  return r;
}

std::string format_metrics_table(const RunResult& r) {
  std::size_t w = 0;
  for (const auto& m : r.metrics) w = std::max(w, m.label.size());
  std::ostringstream out;
  out << fmt::format("{}  ({})\n", r.scenario, r.passed() ? "passed" : "FAILED");
  for (const auto& m : r.metrics)
    out << fmt::format("  {:<{}}  {:>12.4g} {}\n", m.label, w, m.value, m.unit);
  for (const auto& f : r.failed_checks) out << "  check failed: " << f << "\n";
  out << "  run folder: " << r.folder.string() << "\n";
  return out.str();
}

}  // namespace tandem::app
