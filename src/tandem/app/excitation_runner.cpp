#include "tandem/app/excitation_runner.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "tandem/app/run_output.hpp"
#include "tandem/app/sim_run.hpp"
#include "tandem/app/run_mcap.hpp"
#include "tandem/interaction/contact_sensing.hpp"
#include "tandem/runtime/sim_rig.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::app {

namespace {

/// The excitation as one 1 kHz stage: joint set-points, each joint a sine of its own frequency
/// (incommensurate, so the motion visits many orientations and accelerations), faded in and out
/// over 1 s; the F/T readings with the estimated sensor motion are kept (reserved for the run).
/// The robot only through the cycle's measurement and command.
class ExcitationStage : public runtime::Stage {
 public:
  ExcitationStage(const Scenario& s, double period)
      : robot_(s.robot_description), duration_(s.excitation.duration), period_(period),
        sensing_(robot_, *s.tool_description, s.excitation.sensing) {
    const int n = robot_.dof();
    amp_.resize(n);
    freq_.resize(n);
    for (int i = 0; i < n; ++i) {
      // Wrist joints (the last three) swing wide to turn the tool through gravity; the arm less.
      const double a = (i >= n - 3 ? 1.0 : 0.3) * s.excitation.amplitude_scale;
      const auto& l = robot_.joints[static_cast<std::size_t>(i)].limits;
      const double room = std::min(robot_.home[i] - l.lower, l.upper - robot_.home[i]) * 0.9;
      amp_[i] = std::min(a, room);
      freq_[i] = 0.23 + 0.11 * i + 0.037 * i * i;  // Hz
    }
    samples_.reserve(static_cast<std::size_t>(duration_ / period) + 8);
  }
  const char* name() const noexcept override { return "excitation"; }
  void update(runtime::Cycle& c) noexcept override {
    const double t = c.time;
    const runtime::DriverMeasurement& m = *c.measurement;
    const double fade = std::clamp(std::min(t, duration_ - t), 0.0, 1.0);
    const double env = fade * fade * (3 - 2 * fade);
    JointVec q = robot_.home;
    for (int i = 0; i < robot_.dof(); ++i) q[i] += env * amp_[i] * std::sin(2 * M_PI * freq_[i] * t);
    c.command->q_set = q;
    if (first_) {
      sensing_.reset(m.q);
      first_ = false;
    }
    interaction::ContactReading r;
    const Status s = sensing_.update(m.q, m.ft, m.ft_valid, period_, r);
    // Skip the estimator's first 0.2 s.
    if (t > 0.2 && usable(s) && samples_.size() < samples_.capacity()) samples_.push_back({m.ft, r.motion});
  }
  const std::vector<interaction::ToolIdentificationSample>& samples() const { return samples_; }

 private:
  const model::RobotDescription& robot_;
  double duration_, period_;
  interaction::ContactSensing sensing_;
  JointVec amp_, freq_;
  bool first_ = true;
  std::vector<interaction::ToolIdentificationSample> samples_;
};

}  // namespace

std::vector<MetricValue> fit_metrics(const interaction::ToolFit& f) {
  return {
      {"mass_kg", "fitted mass", f.mass, "kg"},
      {"com_x_m", "fitted centre of mass x (sensor frame)", f.com.x(), "m"},
      {"com_y_m", "fitted centre of mass y", f.com.y(), "m"},
      {"com_z_m", "fitted centre of mass z", f.com.z(), "m"},
      {"ixx", "inertia about the COM, Ixx", f.inertia_com(0, 0), "kg·m²"},
      {"iyy", "inertia about the COM, Iyy", f.inertia_com(1, 1), "kg·m²"},
      {"izz", "inertia about the COM, Izz", f.inertia_com(2, 2), "kg·m²"},
      {"ixy", "inertia about the COM, Ixy", f.inertia_com(0, 1), "kg·m²"},
      {"ixz", "inertia about the COM, Ixz", f.inertia_com(0, 2), "kg·m²"},
      {"iyz", "inertia about the COM, Iyz", f.inertia_com(1, 2), "kg·m²"},
      {"offset_force_n", "sensor offset, |force|", f.offset.force.norm(), "N"},
      {"offset_torque_nm", "sensor offset, |torque|", f.offset.torque.norm(), "N·m"},
      {"residual_force_rms_n", "fit residual, force RMS", f.residual_force_rms, "N"},
      {"residual_torque_rms_nm", "fit residual, torque RMS", f.residual_torque_rms, "N·m"},
      {"samples", "samples", static_cast<double>(f.samples), ""},
      {"rank", "rank of the regressor (16 = fully excited)", static_cast<double>(f.rank), ""},
      {"physical", "physically consistent (1 yes, 0 no)", f.physical ? 1.0 : 0.0, ""},
  };
}

RunResult run_excitation(const Scenario& s, const RunOptions& o) {
  const auto& robot = s.robot_description;
  const auto& tool = *s.tool_description;
  sim::Cell cell(robot, tool, s.cell);
  const double period = 1.0 / s.controller_rate;
  runtime::SimRig rig(cell, period);
  ExcitationStage program(s, period);
  rig.add(o.stages_before).add(program).add(o.stages_after);
  const double wall = run_with_progress(rig, robot.home, s.name, o.progress, s.excitation.duration,
                                        std::lround(s.excitation.duration / cell.physics_dt()))
                          .wall_time;

  const interaction::ToolFit fit = interaction::identify_tool(program.samples());
  double true_mass;
  Vec3 true_com;
  Mat3 true_inertia;
  interaction::split_inertial_vector(tool.inertial_vector(robot.tool_mount), true_mass, true_com, true_inertia);
  const double mass_err = 100.0 * std::abs(fit.mass - true_mass) / true_mass;
  const double com_err = 1e3 * (fit.com - true_com).norm();

  RunResult r;
  r.scenario = s.name;
  r.metrics = fit_metrics(fit);
  r.metrics.push_back({"true_mass_kg", "tool file: mass", true_mass, "kg"});
  r.metrics.push_back({"mass_error_percent", "mass error", mass_err, "%"});
  r.metrics.push_back({"com_error_mm", "centre of mass error", com_err, "mm"});
  r.metrics.push_back({"inertia_error_percent", "inertia about the COM, relative error (Frobenius)",
                       100.0 * (fit.inertia_com - true_inertia).norm() / true_inertia.norm(), "%"});
  r.metrics.push_back({"sim_time_s", "simulated time", s.excitation.duration, "s"});
  r.metrics.push_back({"wall_time_s", "wall-clock time", wall, "s"});
  if (mass_err > s.excitation.max_mass_error_percent)
    r.failed_checks.push_back(fmt::format("mass error {:.2f} % > {:g} %", mass_err, s.excitation.max_mass_error_percent));
  if (com_err > s.excitation.max_com_error_mm)
    r.failed_checks.push_back(fmt::format("COM error {:.2f} mm > {:g} mm", com_err, s.excitation.max_com_error_mm));
  if (fit.rank < 16) r.failed_checks.push_back(fmt::format("poor excitation: regressor rank {} < 16", fit.rank));

  r.folder = start_run_folder(o, s, cell.mjcf());
  rig.events.write_csv(r.folder / "events.csv");
  write_run_mcap(r.folder, s, {nullptr, &rig.events, {}});  // its samples are identification.csv
  interaction::write_identification_log(r.folder / "identification.csv", program.samples(), period);
  write_summary(r);
  write_run_report(r, s.description + "\n\nTool: " + tool.description,
                   "identification.csv is the log; `tandem identify-tool identification.csv` fits it again. "
                   "events.csv: the cell's events.", {});
  return r;
}

}  // namespace tandem::app
