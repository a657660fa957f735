#include "tandem/interaction/oscillation_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/numbers.hpp"

namespace tandem::interaction {
namespace {

OscillationIndexInput random_input(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> sym(-1.0, 1.0), pos(0.1, 5.0), damp(0.0, 50.0);
  OscillationIndexInput in;
  for (int j = 0; j < 6; ++j) {
    in.setpoint_velocity[j] = sym(rng);
    in.setpoint_acceleration[j] = 10 * sym(rng);
    in.measured_velocity[j] = sym(rng);
    in.measured_acceleration[j] = 10 * sym(rng);
    in.velocity_bound[j] = pos(rng);
    in.acceleration_bound[j] = 10 * pos(rng);
    in.inertia[j] = pos(rng);
    in.damping[j] = damp(rng);
  }
  return in;
}

/// Eq. 3.5-3.8 written out component by component, as the thesis prints them.
double hand_psi(const OscillationIndexInput& in, double floor) {
  double sum = 0.0;
  for (int j = 0; j < 6; ++j) {
    const double vel_err = in.setpoint_velocity[j] - in.measured_velocity[j];          // (3.6)
    const double acc_err = in.setpoint_acceleration[j] - in.measured_acceleration[j];  // (3.6)
    const double xd_hat = vel_err / std::max(in.velocity_bound[j], floor);             // (3.5)
    const double xdd_hat = acc_err / std::max(in.acceleration_bound[j], floor);        // (3.5)
    const double rd = in.damping[j] / in.inertia[j];                                   // (3.7)
    const double c = xdd_hat + rd * xd_hat;
    sum += c * c;
  }
  return std::sqrt(sum);  // (3.8)
}

/// An input whose ψ is exactly `psi` (one acceleration error on x, unit bound, no damping).
OscillationIndexInput input_with_psi(double psi) {
  OscillationIndexInput in;
  in.setpoint_acceleration[0] = psi;
  return in;
}

TEST(OscillationIndex, MatchesAHandComputationOfEq35To38) {
  // A worked number: x errors 0.1 m/s and 2 m/s² on bounds 0.5 and 4, M = 2, D = 8 (R_d = 4);
  // rz errors -0.2 rad/s, 1 rad/s² on bounds 2 and 5, M = 0.1, D = 0.4 (R_d = 4).
  OscillationIndexInput in;
  in.setpoint_velocity[0] = 0.3;
  in.measured_velocity[0] = 0.2;
  in.setpoint_acceleration[0] = 2.5;
  in.measured_acceleration[0] = 0.5;
  in.velocity_bound[0] = 0.5;
  in.acceleration_bound[0] = 4.0;
  in.inertia[0] = 2.0;
  in.damping[0] = 8.0;
  in.measured_velocity[5] = 0.2;
  in.setpoint_acceleration[5] = 1.0;
  in.velocity_bound[5] = 2.0;
  in.acceleration_bound[5] = 5.0;
  in.inertia[5] = 0.1;
  in.damping[5] = 0.4;
  // x: 2/4 + 4·0.1/0.5 = 1.3; rz: 1/5 + 4·(−0.2/2) = −0.2 → ψ = √(1.69 + 0.04).
  EXPECT_NEAR(oscillation_index(in), std::sqrt(1.73), 1e-14);

  std::mt19937_64 rng(7);
  for (int k = 0; k < 1000; ++k) {
    const OscillationIndexInput r = random_input(rng);
    const double truth = hand_psi(r, kOscillationMinBound);
    EXPECT_NEAR(oscillation_index(r), truth, 1e-12 * (1.0 + truth)) << "case " << k;
  }
}

TEST(OscillationIndex, IsInvariantToScalingErrorsAndBoundsTogether) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> scale(0.01, 100.0);
  for (int k = 0; k < 500; ++k) {
    const OscillationIndexInput in = random_input(rng);
    OscillationIndexInput s = in;
    for (int j = 0; j < 6; ++j) {  // a different robot: bounds (and errors) per axis scaled
      const double cv = scale(rng), ca = scale(rng);
      s.setpoint_velocity[j] *= cv;
      s.measured_velocity[j] *= cv;
      s.velocity_bound[j] *= cv;
      s.setpoint_acceleration[j] *= ca;
      s.measured_acceleration[j] *= ca;
      s.acceleration_bound[j] *= ca;
      const double cm = scale(rng);  // same R_d with other M and D
      s.inertia[j] *= cm;
      s.damping[j] *= cm;
    }
    const double psi = oscillation_index(in);
    EXPECT_NEAR(oscillation_index(s), psi, 1e-11 * (1.0 + psi)) << "case " << k;
  }
  // Scaling the errors alone does change ψ (the test above can fail).
  OscillationIndexInput in = random_input(rng);
  const double psi = oscillation_index(in);
  in.setpoint_acceleration *= 2.0;
  in.measured_acceleration *= 2.0;
  in.setpoint_velocity *= 2.0;
  in.measured_velocity *= 2.0;
  EXPECT_NEAR(oscillation_index(in), 2.0 * psi, 1e-12 * (1 + psi));
}

TEST(OscillationIndex, VanishingBoundsAreFlooredNotDividedBy) {
  std::mt19937_64 rng(3);
  OscillationIndexInput in = random_input(rng);
  in.acceleration_bound[2] = 0.0;  // what cartesian_bounds() returns when |J̇q̇| eats q̈max
  in.velocity_bound[4] = -1e-9;    // garbage below the floor is floored too
  const double psi = oscillation_index(in);
  EXPECT_TRUE(std::isfinite(psi));
  EXPECT_NEAR(psi, hand_psi(in, 1e-3), 1e-12 * psi);
  EXPECT_NEAR(oscillation_index(in, 0.5), hand_psi(in, 0.5), 1e-12 * psi);
  // Large there (errs towards detection): an acceleration error of 0.01 over the floor 1e-3.
  OscillationIndexInput one;
  one.setpoint_acceleration[2] = 0.01;
  one.acceleration_bound[2] = 0.0;
  EXPECT_NEAR(oscillation_index(one), 10.0, 1e-12);
}

TEST(OscillationIndex, SingleSpikeDoesNotRaiseTheFlagSustainedExcessDoes) {
  OscillationIndexParams p;  // ε = 0.2, debounce 3, release 50
  OscillationIndex idx(p);
  const OscillationIndexInput high = input_with_psi(1.0), low = input_with_psi(0.1);
  const OscillationIndexInput at = input_with_psi(0.2);  // ψ = ε satisfies eq. 3.8
  double psi = 0;
  bool det = true;
  ASSERT_EQ(idx.update(low, psi, det), Status::ok);
  EXPECT_NEAR(psi, 0.1, 1e-15);
  EXPECT_FALSE(det);
  // Spikes of 1 and 2 samples, and alternation, never raise it.
  for (int rep = 0; rep < 20; ++rep) {
    idx.update(high, psi, det);
    EXPECT_FALSE(det);
    if (rep % 2) {
      idx.update(high, psi, det);
      EXPECT_FALSE(det);
    }
    idx.update(rep % 3 ? low : at, psi, det);
    EXPECT_FALSE(det);
  }
  // Three consecutive samples do, on the third.
  idx.update(high, psi, det);
  EXPECT_FALSE(det);
  idx.update(high, psi, det);
  EXPECT_FALSE(det);
  idx.update(high, psi, det);
  EXPECT_NEAR(psi, 1.0, 1e-15);
  EXPECT_TRUE(det);
  EXPECT_TRUE(idx.detected());
  // Release: 49 samples below keep it; a new excess restarts the count; 50 clear it.
  for (int k = 0; k < 49; ++k) {
    idx.update(low, psi, det);
    EXPECT_TRUE(det) << k;
  }
  idx.update(high, psi, det);  // one sample above during release: stays, count restarts
  EXPECT_TRUE(det);
  for (int k = 0; k < 49; ++k) {
    idx.update(k % 2 ? low : at, psi, det);
    EXPECT_TRUE(det) << k;
  }
  idx.update(low, psi, det);
  EXPECT_FALSE(det);
  EXPECT_FALSE(idx.detected());
}

TEST(OscillationIndex, DebounceOfOneIsTheThesisRawTest) {
  OscillationIndexParams p;
  p.debounce_samples = 1;
  p.release_samples = 1;
  OscillationIndex idx(p);
  double psi = 0;
  bool det = false;
  idx.update(input_with_psi(0.21), psi, det);
  EXPECT_TRUE(det);
  idx.update(input_with_psi(0.19), psi, det);
  EXPECT_FALSE(det);
  idx.set_threshold(0.1);
  EXPECT_EQ(idx.threshold(), 0.1);
  idx.update(input_with_psi(0.19), psi, det);
  EXPECT_TRUE(det);
  for (double bad : {0.0, -1.0, kNaN, std::numeric_limits<double>::infinity()}) {
    idx.set_threshold(bad);
    EXPECT_EQ(idx.threshold(), 0.1);
  }
  idx.reset();
  EXPECT_FALSE(idx.detected());
}

TEST(OscillationIndex, InvalidInputGivesZeroAndLeavesTheFlagAndCounters) {
  OscillationIndex idx(OscillationIndexParams{});
  double psi = -1;
  bool det = false;
  const OscillationIndexInput high = input_with_psi(1.0);
  idx.update(high, psi, det);
  idx.update(high, psi, det);
  OscillationIndexInput bad = high;
  bad.measured_acceleration[3] = kNaN;
  EXPECT_EQ(idx.update(bad, psi, det), Status::invalid_input);
  EXPECT_EQ(psi, 0.0);
  EXPECT_FALSE(det);
  EXPECT_EQ(oscillation_index(bad), 0.0);
  idx.update(high, psi, det);  // third valid excess: the NaN sample was skipped, not counted
  EXPECT_TRUE(det);
  for (int field = 0; field < 4; ++field) {
    OscillationIndexInput b = high;
    if (field == 0) b.inertia[1] = 0.0;  // R_d undefined
    if (field == 1) b.damping[4] = -1.0;
    if (field == 2) b.velocity_bound[0] = std::numeric_limits<double>::infinity();
    if (field == 3) b.setpoint_velocity[5] = kNaN;
    EXPECT_EQ(idx.update(b, psi, det), Status::invalid_input) << field;
    EXPECT_EQ(psi, 0.0);
    EXPECT_TRUE(det);  // unchanged
  }
  // Finite but absurd values overflow: the index stays finite and says "detected".
  OscillationIndexInput huge;
  huge.setpoint_acceleration.setConstant(1e300);
  huge.acceleration_bound.setConstant(1e-300);
  const double h = oscillation_index(huge);
  EXPECT_TRUE(std::isfinite(h));
  EXPECT_GT(h, 1e300);
}

TEST(OscillationIndex, RejectsBadParameters) {
  auto make = [](auto edit) {
    OscillationIndexParams p;
    edit(p);
    OscillationIndex i(p);
  };
  EXPECT_THROW(make([](OscillationIndexParams& p) { p.threshold = 0.0; }), ConfigError);
  EXPECT_THROW(make([](OscillationIndexParams& p) { p.debounce_samples = 0; }), ConfigError);
  EXPECT_THROW(make([](OscillationIndexParams& p) { p.release_samples = 0; }), ConfigError);
  EXPECT_THROW(make([](OscillationIndexParams& p) { p.min_bound = kNaN; }), ConfigError);
  EXPECT_NO_THROW(make([](OscillationIndexParams&) {}));
}

TEST(OscillationIndex, UpdateDoesNotAllocate) {
  OscillationIndex idx(OscillationIndexParams{});
  std::mt19937_64 rng(5);
  OscillationIndexInput inputs[8];
  for (auto& in : inputs) in = random_input(rng);
  inputs[7].measured_velocity[0] = kNaN;
  double psi = 0, acc = 0;
  bool det = false;
  MallocGuard g;
  for (int k = 0; k < 1000; ++k) {
    idx.update(inputs[k % 8], psi, det);
    acc += psi + oscillation_index(inputs[k % 8]);
  }
  EXPECT_EQ(g.count(), 0);
  EXPECT_GT(acc, 0.0);
}

}  // namespace
}  // namespace tandem::interaction
