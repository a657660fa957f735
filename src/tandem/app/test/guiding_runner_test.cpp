#include "tandem/app/guiding_runner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::app {
namespace {

// scenarios/oscillation-push.yaml up to the end of the first stiff phase (the arm stiffens from
// 400 N/m to 20 kN/m at 2.0-2.5 s and relaxes at 4.5-5.0 s): one translational DOF,
// m(0) = 0.5 kg, d(0) = 5 N·s/m.
Scenario push_scenario(const std::string& method) {
  Scenario s = load_scenario(std::filesystem::path(TANDEM_DATA_DIR) / "scenarios/oscillation-push.yaml");
  s.guiding.controller.stability.method = method;
  s.duration = 6.0;
  return s;
}

// Eq. (3.24) from the logged port signals at every period (issue 16), and the tank's books
// (issue 15): no draw came back limited, and each period's change is stored − drawn.
void expect_passive(const GuidingRun& run, const std::string& what) {
  const auto& m = run.metrics;
  EXPECT_EQ(m.passivity_violations, 0) << what << ": worst margin " << m.passivity_worst_margin << " J";
  EXPECT_GE(m.passivity_worst_margin, -m.passivity_tolerance) << what;
  ASSERT_EQ(run.passivity_margin.size(), run.t.size());
  for (std::size_t i = 0; i < run.t.size(); ++i)
    ASSERT_GE(run.passivity_margin[i], -m.passivity_tolerance) << what << " at t = " << run.t[i];
  EXPECT_EQ(m.limited_draws, 0) << what;
  EXPECT_EQ(m.book_errors, 0) << what;
}

// Acceptance (issue 4): with fixed parameters the stiffened arm drives the loop into an
// oscillation above 5 Hz that grows; it lasts until the arm relaxes.
TEST(GuidingRunner, FixedParametersOscillateAndGrowWhenTheArmStiffens) {
  const Scenario s = push_scenario("none");
  const GuidingRun run = simulate_guiding(s);
  const auto& m = run.metrics;
  ASSERT_FALSE(m.episodes.empty());
  const auto& e = m.episodes.front();
  EXPECT_GT(e.onset, 2.0);           // not before the arm stiffens
  EXPECT_GT(e.frequency_hz, 5.0);
  EXPECT_GT(e.growth, 1.2);          // growing at onset
  EXPECT_GT(e.peak_envelope, 2.0 * s.guiding.oscillation_level);
  EXPECT_GT(e.end - e.onset, 1.5);   // does not die out by itself
  EXPECT_EQ(m.adaptations, 0);
  EXPECT_DOUBLE_EQ(m.max_inertia, 0.5);
  // Fixed parameters keep eq. (3.24) while the robot follows the admittance; the growing
  // oscillation drives the joint limiter, the controller syncs the admittance to what the robot
  // could do (a velocity change outside the port), and the first violation is in such a period.
  EXPECT_GT(m.port_energy, 0.1);
  EXPECT_GT(m.follow_limited_periods, 0);
  if (m.passivity_violations > 0) {
    EXPECT_GT(m.first_passivity_violation, e.onset);
    EXPECT_DOUBLE_EQ(m.last_follow_limited_before_violation, m.first_passivity_violation);
  }
}

// Acceptance (issue 4): with the passive adaptation the same operator's oscillation is detected
// (no later than where the fixed loop's oscillation crosses the level), every oscillating
// stretch is over within 0.5 s, and the tank never goes below delta in any control period.
TEST(GuidingRunner, PassiveAdaptationDetectsAndRestoresWithinHalfASecond) {
  const GuidingRun fixed = simulate_guiding(push_scenario("none"));
  ASSERT_FALSE(fixed.metrics.episodes.empty());
  const double onset = fixed.metrics.episodes.front().onset;
  const GuidingRun run = simulate_guiding(push_scenario("passive"));
  const auto& m = run.metrics;
  EXPECT_GT(m.first_detection, 2.0);
  EXPECT_LE(m.first_detection, onset + 0.05);
  EXPECT_GT(m.adaptations, 0);
  EXPECT_GT(m.max_inertia, 0.8);
  for (const auto& e : m.episodes) EXPECT_LT(e.end - e.onset, 0.5) << "episode at " << e.onset << " s";
  EXPECT_LT(m.force_rms, 0.5 * fixed.metrics.force_rms);
  expect_passive(run, "passive");
}

// Issue 16: the worst-case draw (½ Σ s X̄² per increase) and the actual one (½ ẋᵀ S ẋ) on the
// same operator. Both are passive; the actual draw leaves the tank far fuller, so the inertia can
// grow further, and the oscillation is still over within 0.5 s.
TEST(GuidingRunner, ActualDrawLeavesTheTankFullerThanTheWorstCase) {
  Scenario worst = push_scenario("passive");
  worst.guiding.controller.stability.adaptation.tank_draw = "worst_case";
  const GuidingRun w = simulate_guiding(worst);
  const GuidingRun a = simulate_guiding(push_scenario("passive"));
  expect_passive(a, "actual");
  // The worst case is passive too; its tank, spent to δ, cannot always pay the syncs after the
  // joint limiter (limited draws, the run fails that check), which is why it is not the default.
  EXPECT_EQ(w.metrics.passivity_violations, 0);
  EXPECT_EQ(w.metrics.book_errors, 0);
  EXPECT_LT(w.metrics.min_tank_energy, w.metrics.tank_floor + 1e-9);  // worst case: spent to δ
  EXPECT_GT(a.metrics.min_tank_energy, w.metrics.min_tank_energy + 0.5);
  EXPECT_GE(a.metrics.max_inertia, w.metrics.max_inertia);
  for (const auto& e : a.metrics.episodes) EXPECT_LT(e.end - e.onset, 0.5) << "episode at " << e.onset << " s";
}

// Acceptance of issue 4, kept by issue 16 with the actual draw: the whole 12 s scenario (both
// stiff phases), seeds 1-6: detected, every oscillating stretch over within 0.5 s, passive in
// every period, the tank's books exact.
TEST(GuidingRunner, OneDofAcceptanceHoldsOnSeedsOneToSix) {
  for (int seed = 1; seed <= 6; ++seed) {
    Scenario s = load_scenario(std::filesystem::path(TANDEM_DATA_DIR) / "scenarios/oscillation-push.yaml");
    s.cell.seed = seed;
    const GuidingRun run = simulate_guiding(s);
    const auto& m = run.metrics;
    EXPECT_GT(m.first_detection, 2.0) << "seed " << seed;
    EXPECT_GT(m.adaptations, 0) << "seed " << seed;
    for (const auto& e : m.episodes) EXPECT_LT(e.end - e.onset, 0.5) << "seed " << seed << ", episode at " << e.onset << " s";
    EXPECT_EQ(m.fault_events, 0) << "seed " << seed;
    expect_passive(run, "seed " + std::to_string(seed));
  }
}

// The shipped brushing scenario (thesis sec. 3.5.2, mode 1) passes its own checks on seeds 1-3:
// completed, no controller fault, passive, and the strong grip does make the adaptation act.
// With the former 12 kN/m grip every seed tripped the interlock at the first step towards the
// robot (2.25 s): the robot overshot the hand at its acceleration bound along x.
TEST(GuidingRunner, ShippedBrushingCompletesWithoutFaultOnSeedsOneToThree) {
  for (int seed = 1; seed <= 3; ++seed) {
    Scenario s = load_scenario(std::filesystem::path(TANDEM_DATA_DIR) / "scenarios/oscillation-brushing.yaml");
    s.cell.seed = seed;
    const GuidingRun run = simulate_guiding(s);
    const auto& m = run.metrics;
    EXPECT_TRUE(m.completed) << "seed " << seed;
    EXPECT_EQ(m.fault_events, 0) << "seed " << seed << ": " << m.first_faults;
    EXPECT_GT(m.adaptations, 0) << "seed " << seed;
    EXPECT_GT(m.max_inertia, 1.0) << "seed " << seed;
    expect_passive(run, "seed " + std::to_string(seed));
  }
}

// A tripped interlock latches and the robot holds: the run is not "completed" (issue 15: the
// push task, which has no end of its own, used to report completed whatever happened). The
// operator pushes with ~10-20 N; a 5 N force limit trips at the first push. The whole scenario
// (12 s): the shortened push_scenario() ends before the task does.
TEST(GuidingRunner, AnInterlockTripIsNotACompletedTask) {
  Scenario s = load_scenario(std::filesystem::path(TANDEM_DATA_DIR) / "scenarios/oscillation-push.yaml");
  const GuidingRun plain = simulate_guiding(s);
  EXPECT_TRUE(plain.metrics.completed) << plain.metrics.first_trip << " " << plain.metrics.first_faults;
  s.guiding.controller.interlocks.max_contact_force = 5.0;
  const GuidingRun run = simulate_guiding(s);
  EXPECT_EQ(run.metrics.first_trip, "max_force");
  EXPECT_GT(run.metrics.fault_events, 0);
  EXPECT_FALSE(run.metrics.completed);
}

TEST(GuidingRunner, BaselinesAlsoStopTheOscillationOnTheSameOperator) {
  for (const char* method : {"vibration_index", "fft_index"}) {
    const GuidingRun run = simulate_guiding(push_scenario(method));
    EXPECT_GT(run.metrics.max_inertia, 1.0) << method;
    EXPECT_GT(run.metrics.passivity_tolerance, 0.0) << method;  // computed (reported, not required: no tank)
    for (const auto& e : run.metrics.episodes) EXPECT_LT(e.end - e.onset, 0.5) << method << " at " << e.onset;
  }
}

// The unpaid-draw check can fail (issue 15: "T ≥ δ" is the tank's clamp and proves nothing).
// Algorithm 1 sizes its steps so the tank cannot be emptied, so on the shipped scenarios every
// draw is paid; what can go unpaid is a sync (the joint limiter cut the admittance's motion and
// the tank pays the velocity change). The fixed-parameter push drives the limiter (see
// FixedParametersOscillate...); a tank of 1 µJ above δ cannot pay those.
TEST(GuidingRunner, ATankTooSmallForTheSyncsFailsTheUnpaidDrawCheck) {
  Scenario s = push_scenario("passive");
  auto& tank = s.guiding.controller.stability.adaptation.tank;
  tank.max_energy = tank.min_energy + 1e-6;
  tank.initial_state = std::sqrt(2.0 * (tank.min_energy + 0.5e-6));
  const GuidingRun run = simulate_guiding(s);
  EXPECT_GT(run.metrics.follow_limited_periods, 0);
  EXPECT_GT(run.metrics.limited_draws, 0);  // measured 1224 of 2701 limited periods
  EXPECT_EQ(run.metrics.book_errors, 0);  // a limited draw takes only what is there
}

}  // namespace
}  // namespace tandem::app
