#include "tandem/interaction/vibration_index.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::interaction {
namespace {

Vec6 channel0(double x) {
  Vec6 v = Vec6::Zero();
  v[0] = x;
  return v;
}

// A sinusoid of amplitude A and frequency f has 2f swings of 2A per second: index 4 A f.
TEST(VibrationIndex, ScoresASinusoidAtFourTimesAmplitudeTimesFrequency) {
  VibrationIndexParams p;
  VibrationIndex vi(p);
  Vec6 index, scale;
  const double A = 0.03, f = 12.0;
  for (int k = 0; k < 2000; ++k)
    vi.update(channel0(A * std::sin(2 * std::numbers::pi * f * k * p.sample_period)), index, scale);
  EXPECT_NEAR(index[0], 4 * A * f, 0.1 * 4 * A * f);
  EXPECT_GT(scale[0], 1.0);
}

// Slow guidance (swings slower than max_half_period) and sensor noise below min_swing are not
// vibration: the parameters stay at 1x.
TEST(VibrationIndex, IgnoresSlowMotionAndSmallNoise) {
  VibrationIndexParams p;
  VibrationIndex vi(p);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.001);
  Vec6 index, scale;
  for (int k = 0; k < 3000; ++k)
    vi.update(channel0(0.3 * std::sin(2 * std::numbers::pi * 0.5 * k * p.sample_period) + noise(rng)), index, scale);
  EXPECT_LT(index[0], p.index_low);
  EXPECT_EQ(scale[0], 1.0);
}

TEST(VibrationIndex, SchedulesLinearlyBetweenOneAndMaxScale) {
  VibrationIndexParams p;
  VibrationIndex vi(p);
  EXPECT_DOUBLE_EQ(vi.scale_for(p.index_low), 1.0);
  EXPECT_DOUBLE_EQ(vi.scale_for(p.index_high * 2), p.max_scale);
  EXPECT_NEAR(vi.scale_for(0.5 * (p.index_low + p.index_high)), 0.5 * (1 + p.max_scale), 1e-12);
}

TEST(VibrationIndex, SkipsNaNAndRejectsBadParameters) {
  VibrationIndex vi{VibrationIndexParams{}};
  Vec6 index = Vec6::Constant(-1), scale;
  EXPECT_EQ(vi.update(channel0(std::nan("")), index, scale), Status::invalid_input);
  EXPECT_TRUE(index.allFinite());
  VibrationIndexParams bad;
  bad.index_low = 3;
  bad.index_high = 2;
  EXPECT_THROW(VibrationIndex{bad}, ConfigError);
}

TEST(VibrationIndex, UpdateDoesNotAllocate) {
  VibrationIndexParams p;
  p.channels = 6;
  VibrationIndex vi(p);
  Vec6 index, scale;
  MallocGuard g;
  for (int k = 0; k < 1000; ++k) vi.update(Vec6::Constant(std::sin(0.07 * k)), index, scale);
  EXPECT_EQ(g.count(), 0);
}

}  // namespace
}  // namespace tandem::interaction
