#include "tandem/interaction/fft_instability_index.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::interaction {
namespace {

Vec6 channel0(double x) {
  Vec6 v = Vec6::Zero();
  v[0] = x;
  return v;
}

// A sinusoid above the crossover reads its RMS amplitude (A/√2) within the leakage of the
// Hann window; one below the crossover reads almost nothing.
TEST(FftInstabilityIndex, ReadsTheRmsOfContentAboveTheCrossover) {
  FftIndexParams p;
  p.decay = 0.0;  // raw index, no recursive max
  for (double f : {8.0, 15.0, 40.0}) {
    FftInstabilityIndex fi(p);
    Vec6 index, added;
    const double A = 3.0;
    for (int k = 0; k < 1000; ++k)
      fi.update(channel0(10.0 + A * std::sin(2 * std::numbers::pi * f * k * p.sample_period)), index, added);
    EXPECT_NEAR(index[0], A / std::sqrt(2.0), 0.1 * A) << f << " Hz";
    EXPECT_NEAR(added[0], p.inertia_gain * (index[0] - p.dead_band), 1e-12);
  }
  FftInstabilityIndex fi(p);
  Vec6 index, added;
  for (int k = 0; k < 1000; ++k)
    fi.update(channel0(5.0 * std::sin(2 * std::numbers::pi * 0.5 * k * p.sample_period)), index, added);
  EXPECT_LT(index[0], p.dead_band);
  EXPECT_EQ(added[0], 0.0);
}

// The recursive maximum holds the index after the oscillation stops and lets it decay at the
// configured rate.
TEST(FftInstabilityIndex, RecursiveMaxDecaysAfterTheOscillation) {
  FftIndexParams p;
  FftInstabilityIndex fi(p);
  Vec6 index, added;
  for (int k = 0; k < 600; ++k) fi.update(channel0(4.0 * std::sin(2 * std::numbers::pi * 12 * k * 1e-3)), index, added);
  const double peak = index[0];
  for (int k = 0; k < 1000; ++k) fi.update(channel0(0.0), index, added);
  EXPECT_NEAR(index[0], peak * std::pow(p.decay, 1000), 1e-9 + 0.02 * peak);
}

TEST(FftInstabilityIndex, RejectsBadParametersAndSkipsNaN) {
  FftIndexParams bad;
  bad.window_samples = 200;
  EXPECT_THROW(FftInstabilityIndex{bad}, ConfigError);
  bad = {};
  bad.crossover_hz = 600;
  EXPECT_THROW(FftInstabilityIndex{bad}, ConfigError);
  FftInstabilityIndex fi{FftIndexParams{}};
  Vec6 index, added;
  EXPECT_EQ(fi.update(channel0(INFINITY), index, added), Status::invalid_input);
  EXPECT_TRUE(index.allFinite());
}

TEST(FftInstabilityIndex, UpdateDoesNotAllocate) {
  FftIndexParams p;
  p.channels = 6;
  FftInstabilityIndex fi(p);
  Vec6 index, added;
  MallocGuard g;
  for (int k = 0; k < 600; ++k) fi.update(Vec6::Constant(std::sin(0.07 * k)), index, added);
  EXPECT_EQ(g.count(), 0);
}

}  // namespace
}  // namespace tandem::interaction
