#include "tandem/app/coaching_runner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace tandem::app {
namespace {

Scenario load(const std::string& name) {
  return load_scenario(std::filesystem::path(TANDEM_DATA_DIR) / "scenarios" / name);
}

// Issue 5 acceptance on scenarios/coaching-single.yaml (8.3 s simulated, under a second here):
// one correction detected and released, the tank never below δ in any period, the stiffness
// back at nominal after the release, the joined path meeting its constraints to 1e-9 and
// reaching the retained path, and the correction kept in place when start and goal move 10 cm.
TEST(CoachingRunner, SingleCorrectionIsDetectedRejoinedAndKeptInPlace) {
  const Scenario s = load("coaching-single.yaml");
  const CoachingRun run = simulate_coaching(s);
  for (const auto& f : run.failed_checks) ADD_FAILURE() << f;
  EXPECT_EQ(run.metric("grasps_detected"), 1);
  EXPECT_EQ(run.metric("releases_detected"), 1);
  EXPECT_EQ(run.metric("rejoins"), 1);
  // Tank, every period from the traces: every joule accounted for (T changes by exactly what was
  // stored minus what was drawn), the eq. 4.27 plan always paid in full (no draw cut at δ; T ≥ δ
  // itself is the tank's clamp and is not evidence), and the stiffness rise after the release
  // paid from it (the drawn energy is not zero).
  EXPECT_EQ(run.metric("tank_limited_draws"), 0);
  EXPECT_LE(run.metric("spring_books_error_j"), 1e-9);
  double drawn = 0.0;
  for (std::size_t i = 0; i < run.tank.size(); ++i) {
    ASSERT_GE(run.tank_stored[i], 0.0) << "t = " << run.t[i];
    ASSERT_GE(run.tank_drawn[i], 0.0) << "t = " << run.t[i];
    if (i > 0) {
      ASSERT_NEAR(run.tank[i], run.tank[i - 1] + run.tank_stored[i] - run.tank_drawn[i], 1e-9) << "t = " << run.t[i];
    }
    drawn += run.tank_drawn[i];
  }
  EXPECT_GT(drawn, 0.0);
  // Stiffness: compliant while correcting, nominal again at the end.
  const auto& k = s.coaching.controller.coaching.stiffness;
  bool saw_compliant = false;
  for (std::size_t i = 0; i < run.t.size(); ++i) saw_compliant = saw_compliant || run.stiffness_x[i] == k.compliant[0];
  EXPECT_TRUE(saw_compliant);
  EXPECT_EQ(run.stiffness_x.back(), k.nominal[0]);
  EXPECT_EQ(run.phase.back(), 0.0);
  // Braking damper (eq. 4.29): the correction was faster than 0.2 m/s, and B was on then.
  EXPECT_GT(run.metric("peak_correcting_speed"), 0.2);
  EXPECT_GT(run.metric("braking_time_s"), 0.05);
  // The correction really moved the path (about the 8 cm lift).
  EXPECT_GT(run.metric("correction_size_mm"), 50.0);
  // Joined path: the optimum of eq. 4.30 (an independent dense KKT solve, see the runner's
  // tolerance), start at the release point, end on the retained path.
  ASSERT_EQ(run.joins.size(), 1u);
  const CoachingJoin& j = run.joins[0];
  EXPECT_LE(j.dense_deviation, 1e-8);  // measured 3.5e-10
  EXPECT_GT(j.joined.size(), 100u);  // a real join, not a 3-sample tail
  EXPECT_LE((j.joined.front().position - j.release.position).norm(), 1e-9);
  const Vec3 step_opt = j.joined[0].position - j.joined[1].position;
  const Vec3 step_cr = j.release_prev.position - j.release.position;
  EXPECT_LE((step_opt - step_cr).norm(), 1e-9);
  EXPECT_GT(j.reach_time, 0.0);
  EXPECT_LE((j.joined.back().position - j.retained.back().position).norm(), s.coaching.join_tolerance);
  // The corresponding point is where the old path is at the release time.
  EXPECT_GT((j.corresponding.position - j.release.position).norm(), 0.005);
  // Start and goal moved 10 cm: the segmented DMPs keep the correction (within the scenario's
  // limit, 0.2 mm); one DMP moves it by the shift (a DMP's rollout translates with start and
  // goal), up to its fit error.
  EXPECT_LE(run.metric("replan_fixed_deviation_mm"), s.coaching.replan.max_fixed_deviation_mm);
  EXPECT_GT(run.metric("replan_single_deviation_mm"), 99.0);
  EXPECT_LT(run.metric("replan_single_deviation_mm"), 101.0);
  // Tracking before the grasp: the TCP lags the reference by the drive's delay, no more.
  EXPECT_LE(run.metric("tracking_tcp_error_max_mm"), run.metric("tracking_tcp_error_limit_mm"));
  EXPECT_GT(run.metric("tracking_tcp_error_max_mm"),
            0.5 * run.metric("tracking_tcp_error_limit_mm"));  // measured 0.26 of 0.43 mm
  EXPECT_EQ(run.metric("fault_events"), 0);
}

// Issue 5 acceptance on scenarios/coaching-obstacle.yaml: the repulsive coupling term changes a
// longer stretch of the path than the manual correction, which clears the obstacle.
TEST(CoachingRunner, RepulsiveBaselineChangesALongerStretchThanTheManualCorrection) {
  const CoachingRun run = simulate_coaching(load("coaching-obstacle.yaml"));
  for (const auto& f : run.failed_checks) ADD_FAILURE() << f;
  EXPECT_LT(run.metric("nominal_clearance_mm"), 0.0);  // the taught path hits it
  EXPECT_GT(run.metric("manual_clearance_mm"), 0.0);
  EXPECT_GT(run.metric("baseline_changed_length_m"), run.metric("manual_changed_length_m"));
  EXPECT_GT(run.metric("manual_changed_length_m"), 0.02);
  EXPECT_LE(run.metric("replan_fixed_deviation_mm"), 0.25);  // the scenario's limit
}

TEST(CoachingRunner, MultipleCorrectionsInDifferentPlanes) {
  const CoachingRun run = simulate_coaching(load("coaching-multiple.yaml"));
  for (const auto& f : run.failed_checks) ADD_FAILURE() << f;
  EXPECT_EQ(run.metric("rejoins"), 2);
  ASSERT_EQ(run.correction_samples.size(), 2u);
  EXPECT_EQ(run.joins.size(), 2u);
}

// The seed is another repetition: the cell's F/T noise and the operator's wander while
// correcting (intent_wander) come from cell.seed, so the correction differs from seed to seed,
// and the same seed gives the same run.
TEST(CoachingRunner, TheSeedVariesTheCorrectionAndTheSameSeedRepeatsIt) {
  Scenario s = load("coaching-single.yaml");
  s.cell.seed = 4;
  const CoachingRun a = simulate_coaching(s), again = simulate_coaching(s);
  s.cell.seed = 5;
  const CoachingRun b = simulate_coaching(s);
  for (const auto& f : b.failed_checks) ADD_FAILURE() << f;
  EXPECT_EQ(a.metric("correction_size_mm"), again.metric("correction_size_mm"));
  EXPECT_EQ(a.metric("replan_fixed_deviation_mm"), again.metric("replan_fixed_deviation_mm"));
  // Measured 83.01 and 82.06 mm, 0.135 and 0.116 mm (the wander is 3 mm per axis).
  EXPECT_GT(std::abs(a.metric("correction_size_mm") - b.metric("correction_size_mm")), 0.1);
  EXPECT_NE(a.metric("replan_fixed_deviation_mm"), b.metric("replan_fixed_deviation_mm"));
  // Without the wander the seed still moves the F/T noise (0.05 N), which the hand's push lifts
  // past the dead-band while correcting.
  s.coaching.intent_wander = 0.0;
  const CoachingRun c = simulate_coaching(s);
  s.cell.seed = 4;
  const CoachingRun d = simulate_coaching(s);
  EXPECT_NE(c.metric("correction_size_mm"), d.metric("correction_size_mm"));
}

// The tracking limit is the drive's delay at the peak speed, so an error the drive does not
// explain fails it: 50 urad steps of the measured joints give 0.71 mm against the 0.43 mm limit
// (measured; the former fixed 3 mm limit let it pass).
TEST(CoachingRunner, TrackingCheckFailsOnAnErrorTheDriveDoesNotExplain) {
  Scenario s = load("coaching-single.yaml");
  s.cell.encoder_resolution = 5e-5;  // rad
  const CoachingRun run = simulate_coaching(s);
  EXPECT_GT(run.metric("tracking_tcp_error_max_mm"), run.metric("tracking_tcp_error_limit_mm"));
  bool named = false;
  for (const auto& f : run.failed_checks) named = named || f.rfind("tracking error", 0) == 0;
  EXPECT_TRUE(named);
}

TEST(CoachingRunner, BadCorrectionsAreRejectedAtLoadTime) {
  const auto dir = std::filesystem::temp_directory_path() / "tandem_coaching_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "bad.yaml";
  {
    std::ofstream f(file);
    f << "type: coaching\ncoaching:\n  path: {duration: 5}\n  corrections:\n"
         "    - {start: 1.0, end: 2.0, offset: [0, 0, 0.05]}\n"
         "    - {start: 2.2, end: 3.0, offset: [0, 0, 0.05]}\n";
  }
  EXPECT_THROW(load_scenario(file), ConfigError);  // the second starts 0.2 s after the first ends
  {
    std::ofstream f(file);
    f << "type: coaching\ncoaching:\n  path: {duration: 5}\n  corrections:\n"
         "    - {start: 4.0, end: 5.2, offset: [0, 0, 0.05]}\n";
  }
  EXPECT_THROW(load_scenario(file), ConfigError);  // ends after the path
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tandem::app
