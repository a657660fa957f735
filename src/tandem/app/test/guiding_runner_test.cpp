#include "tandem/app/guiding_runner.hpp"

#include <gtest/gtest.h>

namespace tandem::app {
namespace {

Scenario push_scenario(const std::string& method, double duration) {
  Scenario s = load_scenario(std::filesystem::path(TANDEM_DATA_DIR) / "scenarios/oscillation-push.yaml");
  s.guiding.controller.stability.method = method;
  s.duration = duration;
  return s;
}

// The one-DOF push of scenarios/oscillation-push.yaml up to the end of the first stiff phase:
// with fixed parameters (m = 0.5 kg, d = 5 Ns/m) the stiffened arm drives the loop into an
// oscillation above 5 Hz that grows at its onset.
TEST(GuidingRunner, FixedParametersOscillateWhenTheArmStiffens) {
  const GuidingRun run = simulate_guiding(push_scenario("none", 4.5));
  const auto& m = run.metrics;
  ASSERT_FALSE(m.episodes.empty());
  const auto& e = m.episodes.front();
  EXPECT_GT(e.onset, 1.9);  // not before the arm stiffens (2.0-2.5 s)
  EXPECT_GT(e.frequency_hz, 5.0);
  EXPECT_GT(e.growth, 1.0);
  EXPECT_EQ(m.adaptations, 0);
  EXPECT_DOUBLE_EQ(m.max_inertia, 0.5);
}

// With the passive adaptation the oscillation is detected, the inertia grows, and the tank
// never goes below delta in any control period (min over every period).
TEST(GuidingRunner, PassiveAdaptationDetectsAndKeepsTheTankAboveDelta) {
  const GuidingRun run = simulate_guiding(push_scenario("passive", 4.5));
  const auto& m = run.metrics;
  EXPECT_GT(m.first_detection, 1.9);
  EXPECT_GT(m.adaptations, 0);
  EXPECT_GT(m.max_inertia, 0.6);
  EXPECT_GE(m.min_tank_energy, m.tank_floor - 1e-12);
  for (double T : run.tank) ASSERT_GE(T, m.tank_floor - 1e-12);
}

TEST(GuidingRunner, BaselinesRaiseTheInertiaOnTheSameOperator) {
  for (const char* method : {"vibration_index", "fft_index"}) {
    const GuidingRun run = simulate_guiding(push_scenario(method, 4.5));
    EXPECT_GT(run.metrics.max_inertia, 0.6) << method;
  }
}

}  // namespace
}  // namespace tandem::app
