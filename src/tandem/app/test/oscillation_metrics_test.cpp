#include "tandem/app/oscillation_metrics.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace tandem::app {
namespace {

// A 0.4 Hz guiding motion with a 10 Hz burst from 2 to 3 s: one episode, at the burst, with
// its frequency; the slow motion alone is not an oscillation.
TEST(OscillationMetrics, FindsTheBurstItsFrequencyAndItsEnd) {
  const double dt = 1e-3;
  std::vector<double> v;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * dt;
    const double burst = (t >= 2.0 && t < 3.0) ? 0.05 * std::sin(2 * std::numbers::pi * 10 * t) : 0.0;
    v.push_back(0.2 * std::sin(2 * std::numbers::pi * 0.4 * t) + burst);
  }
  const auto e = oscillation_episodes(v, dt);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NEAR(e[0].onset, 2.0, 0.06);
  EXPECT_NEAR(e[0].end, 3.0, 0.06);
  EXPECT_NEAR(e[0].frequency_hz, 10.0, 0.1);  // measured 10.03 Hz
  EXPECT_TRUE(e[0].ended);
}

TEST(OscillationMetrics, GrowthIsAboveOneForAGrowingOscillation) {
  const double dt = 1e-3;
  std::vector<double> v(1000, 0.0);
  for (int k = 500; k < 1000; ++k) v[k] = 0.01 * std::exp(8.0 * (k - 500) * dt) * std::sin(2 * std::numbers::pi * 12 * k * dt);
  const auto e = oscillation_episodes(v, dt);
  ASSERT_FALSE(e.empty());
  EXPECT_GT(e[0].growth, 1.5);
  EXPECT_FALSE(e.back().ended);
}

TEST(OscillationMetrics, ZeroCrossingsUseTheBand) {
  EXPECT_EQ(zero_crossings({-1, 1, -1, 1}, 0.5), 3);
  EXPECT_EQ(zero_crossings({-0.1, 0.1, -0.1, 0.1, 1.0}, 0.5), 0);  // noise inside the band
  EXPECT_EQ(zero_crossings({-1, 0.1, -0.1, 0.2, 1.0}, 0.5), 1);
}

}  // namespace
}  // namespace tandem::app
