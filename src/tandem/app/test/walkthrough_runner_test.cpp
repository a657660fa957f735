// The walk-through acceptance figures of the painting scenario, in the MuJoCo cell.
#include "tandem/app/walkthrough_runner.hpp"

#include <gtest/gtest.h>

#include "tandem/interaction/contact_sensing.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::app {
namespace {

TEST(WalkthroughScenario, TeachPlayBackAndCompensateAtPaintingSpeed) {
  const Scenario s = load_scenario(model::data_dir() / "scenarios/walkthrough-painting.yaml");
  RunOptions o;
  o.runs_root = std::filesystem::temp_directory_path() / "tandem_walkthrough_test";
  o.progress = false;
  const RunResult r = run_walkthrough(s, o);
  for (const auto& m : r.metrics) std::printf("  %-34s %10.4g %s\n", m.key.c_str(), m.value, m.unit.c_str());
  EXPECT_TRUE(r.passed()) << (r.failed_checks.empty() ? "" : r.failed_checks.front());
  // Painting speed, taught by hand and played back.
  EXPECT_GT(r.metric("teach_peak_speed"), 1.9);
  EXPECT_GT(r.metric("playback_peak_speed"), 1.9);
  // While guiding, the handle follows the hand intent (a 600 N/m arm: ~2 cm at 10 N).
  EXPECT_LT(r.metric("teach_intent_following_rms_mm"), 30.0);
  // Playback reproduces the taught path (geometric distance, what a painter sees on the panel):
  // the drive's error that is not its delay grows with the jerk, |q'''| / w^3 = 0.07 mm at the
  // strokes' peak jerk (timed_error_budget.hpp); measured 0.030 mm RMS.
  // (The scenario's own check, 1 mm, is the painting tolerance.)
  EXPECT_LT(r.metric("playback_path_error_rms_mm"), 0.1);
  // In time, the TCP lags the taught timing by the drive delay: 2.5 ms predicted from the
  // servo, 2.75 ms fitted; the timed error (2.5 mm RMS at 0.90 m/s RMS speed) stays within the
  // runner's limit v_rms (d + T_c) + 0.1 mm, and what is left once the lag is removed is the
  // jerk-driven part (< 0.1 mm as above).
  EXPECT_NEAR(r.metric("playback_lag_ms"), r.metric("drive_delay_ms"), 1.0);
  EXPECT_LT(r.metric("playback_timed_error_rms_mm"), r.metric("playback_timed_error_limit_mm"));
  EXPECT_GT(r.metric("playback_timed_error_rms_mm"), 0.5 * r.metric("playback_speed_rms") * r.metric("drive_delay_ms"));
  EXPECT_LT(r.metric("playback_lag_corrected_error_rms_mm"), 0.1);
  // Nobody touching at up to 2 m/s: dynamic compensation within 1 N RMS and 3 N peak, and far
  // better than static-only compensation on the same run.
  EXPECT_LE(r.metric("residual_force_rms_dynamic"), 1.0);
  EXPECT_LE(r.metric("residual_force_peak_dynamic"), 3.0);
  EXPECT_GT(r.metric("residual_force_rms_static"), 3.0 * r.metric("residual_force_rms_dynamic"));
  EXPECT_EQ(r.metric("fault_events"), 0.0);
  EXPECT_TRUE(std::filesystem::exists(r.folder / "taught_path.csv"));
  std::filesystem::remove_all(o.runs_root);
}

// A sensor drifting 2 N over 60 s: the contact estimate is off by the drift until re-zeroed at
// rest with the tool attached (eq. 2.7), then within 0.25 N.
TEST(WalkthroughScenario, ReZeroingRemovesSensorDrift) {
  const auto robot = model::load_robot(model::find_robot_file("ur5"));
  const auto tool = model::load_tool(model::find_tool_file("spray_gun"));
  sim::CellParams p;
  p.ft.drift_time_constant = 600.0;
  p.ft.force_drift = 2.0 / (1.0 - std::exp(-60.0 / 600.0));  // 2 N reached at t = 60 s
  sim::Cell cell(robot, tool, p);
  interaction::ContactSensing sensing(robot, tool, interaction::ContactSensingParams{});
  cell.command_joint_positions(robot.home);
  cell.step();
  sensing.reset(cell.read_joint_state().q);
  sensing.zero(cell.read_joint_state().q, cell.read_ft());
  auto error_now = [&] {
    interaction::ContactReading r;
    double sum = 0;
    for (int k = 0; k < 200; ++k) {  // average over 0.1 s: the sensor noise is not the question
      cell.step();
      cell.step();
      sensing.update(cell.read_joint_state().q, cell.read_ft(), true, 0.001, r);
      sum += r.contact_S.raw.force.norm();
    }
    return sum / 200;
  };
  cell.run_for(60.0);
  const double before = error_now();
  sensing.zero(cell.read_joint_state().q, cell.read_ft());
  const double after = error_now();
  std::printf("  drift error before re-zero %.3f N, after %.3f N\n", before, after);
  // Measured 2.027 N before and 0.083 N after (the 0.1 s average of the sensor noise and what
  // the sensor drifts in that time).
  EXPECT_NEAR(before, 2.0, 0.1);
  EXPECT_LE(after, 0.25);
}

}  // namespace
}  // namespace tandem::app
