#include "tandem/interaction/stability_adaptation.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::interaction {
namespace {

const Vec6 kM0 = (Vec6() << 0.5, 0.5, 0.5, 0.1, 0.1, 0.1).finished();
const Vec6 kD0 = (Vec6() << 5, 5, 5, 0.4, 0.4, 0.4).finished();

/// A 12 Hz oscillation of growing amplitude on x: the set-point and the measured motion in
/// opposite phase (what a loop going unstable looks like), with the contact force oscillating.
StabilityInput oscillating(double t, double amplitude) {
  StabilityInput in;
  const double w = 2 * std::numbers::pi * 12;
  in.setpoint_velocity[0] = amplitude * std::sin(w * t);
  in.setpoint_acceleration[0] = amplitude * w * std::cos(w * t);
  in.measured_velocity[0] = -in.setpoint_velocity[0];
  in.measured_acceleration[0] = -in.setpoint_acceleration[0];
  in.velocity_bound = Vec6::Constant(2.0);
  in.acceleration_bound = Vec6::Constant(20.0);
  in.contact_wrench[0] = 200 * amplitude * std::sin(w * t);
  return in;
}

class EveryMethod : public ::testing::TestWithParam<const char*> {};

// Every adaptive method raises the inertia on a rising oscillation and never goes below M(0);
// the passive one never takes the tank below delta, and keeps D/M at its initial ratio.
TEST_P(EveryMethod, RaisesInertiaOnAnOscillationWithItsInvariants) {
  StabilityParams p;
  p.method = GetParam();
  StabilityAdaptation s(p, kM0, kD0);
  StabilityOutput out;
  double max_m = 0;
  for (int k = 0; k < 1500; ++k) {
    const double t = k * 1e-3;
    ASSERT_EQ(s.update(oscillating(t, 0.02 + 0.1 * t), out), Status::ok);
    ASSERT_GE((out.inertia - kM0).minCoeff(), -1e-12);
    if (p.method == std::string("passive")) {
      ASSERT_GE(out.tank_energy, p.adaptation.tank.min_energy - 1e-12) << "t = " << t;
      for (int j = 0; j < 6; ++j) ASSERT_NEAR(out.damping[j] / out.inertia[j], kD0[j] / kM0[j], 1e-9);
    }
    max_m = std::max(max_m, out.inertia[0]);
  }
  EXPECT_GT(out.psi, p.index.threshold);
  EXPECT_TRUE(out.detected);
  if (p.method == std::string("none")) {  // detects, but keeps M(0), D(0)
    EXPECT_EQ(max_m, kM0[0]);
    EXPECT_EQ(s.adaptations(), 0);
  } else {
    EXPECT_GT(max_m, 1.2 * kM0[0]) << GetParam();
    EXPECT_GT(s.adaptations(), 0);
  }
}

TEST_P(EveryMethod, QuietMotionKeepsTheInitialParameters) {
  StabilityParams p;
  p.method = GetParam();
  StabilityAdaptation s(p, kM0, kD0);
  StabilityOutput out;
  for (int k = 0; k < 1500; ++k) {
    StabilityInput in;  // slow, well-tracked guidance
    in.setpoint_velocity[0] = 0.2 * std::sin(2 * std::numbers::pi * 0.5 * k * 1e-3);
    in.measured_velocity[0] = 0.99 * in.setpoint_velocity[0];
    in.velocity_bound = Vec6::Constant(2.0);
    in.acceleration_bound = Vec6::Constant(20.0);
    in.contact_wrench[0] = 3 * in.setpoint_velocity[0];
    ASSERT_EQ(s.update(in, out), Status::ok);
  }
  EXPECT_LT((out.inertia - kM0).cwiseAbs().maxCoeff(), 1e-12) << GetParam();
  EXPECT_EQ(s.adaptations(), 0);
}

TEST_P(EveryMethod, NaNChangesNothingAndUpdateDoesNotAllocate) {
  StabilityParams p;
  p.method = GetParam();
  StabilityAdaptation s(p, kM0, kD0);
  StabilityOutput out;
  StabilityInput bad = oscillating(0.1, 0.1);
  bad.measured_velocity[2] = std::nan("");
  EXPECT_EQ(s.update(bad, out), Status::invalid_input);
  EXPECT_EQ(out.inertia, kM0);
  MallocGuard g;
  for (int k = 0; k < 500; ++k) s.update(oscillating(k * 1e-3, 0.1), out);
  EXPECT_EQ(g.count(), 0);
}

INSTANTIATE_TEST_SUITE_P(Methods, EveryMethod, ::testing::Values("passive", "vibration_index", "fft_index", "none"),
                         [](const auto& param_info) { return std::string(param_info.param); });

TEST(StabilityAdaptation, RejectsAnUnknownMethod) {
  StabilityParams p;
  p.method = "magic";
  EXPECT_THROW(StabilityAdaptation(p, kM0, kD0), ConfigError);
}

}  // namespace
}  // namespace tandem::interaction
