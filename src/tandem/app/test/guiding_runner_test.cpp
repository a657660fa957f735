#include "tandem/app/guiding_runner.hpp"

#include <gtest/gtest.h>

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
  EXPECT_GE(m.min_tank_energy, m.tank_floor - 1e-12);
  for (double T : run.tank) ASSERT_GE(T, m.tank_floor - 1e-12);
}

TEST(GuidingRunner, BaselinesAlsoStopTheOscillationOnTheSameOperator) {
  for (const char* method : {"vibration_index", "fft_index"}) {
    const GuidingRun run = simulate_guiding(push_scenario(method));
    EXPECT_GT(run.metrics.max_inertia, 1.0) << method;
    for (const auto& e : run.metrics.episodes) EXPECT_LT(e.end - e.onset, 0.5) << method << " at " << e.onset;
  }
}

}  // namespace
}  // namespace tandem::app
