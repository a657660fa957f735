#include "tandem/interaction/variable_stiffness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/numbers.hpp"

namespace tandem::interaction {
namespace {

Vec6 v6(double a, double b, double c, double d, double e, double f) {
  return (Vec6() << a, b, c, d, e, f).finished();
}

TEST(VariableStiffness, DefaultsAreTheThesisValues) {
  VariableStiffness vs(VariableStiffnessParams{});
  EXPECT_EQ(vs.stiffness(), v6(200, 200, 200, 20, 20, 20));  // K_d of sec. 4.6
  EXPECT_TRUE(vs.at_nominal());
  EXPECT_DOUBLE_EQ(vs.tank().energy(), 2.0);
  EXPECT_FALSE(vs.stiffening());
}

TEST(VariableStiffness, RejectsBadParameters) {
  VariableStiffnessParams p;
  p.compliant[1] = 300;  // above nominal
  EXPECT_THROW(VariableStiffness{p}, ConfigError);
  p = {};
  p.max_error = 0.0;
  EXPECT_THROW(VariableStiffness{p}, ConfigError);
  p = {};
  p.interval = kNaN;
  EXPECT_THROW(VariableStiffness{p}, ConfigError);
  p = {};
  p.tank.initial_state = 0.1;  // T(0) = 0.005 J < δ
  EXPECT_THROW(VariableStiffness{p}, ConfigError);
}

TEST(VariableStiffness, SoftenDropsToCompliantAndStoresTheReleasedSpringEnergy) {
  VariableStiffnessParams p;
  p.compliant = v6(20, 0, 0, 0, 0, 0);
  VariableStiffness vs(p);
  const Vec6 e = v6(0.05, -0.02, 0.0, 0.1, 0.0, 0.0);
  ASSERT_EQ(vs.soften(e), Status::ok);
  EXPECT_EQ(vs.stiffness(), p.compliant);
  // ½ Σ Δk e²: ½ (180·0.0025 + 200·0.0004 + 20·0.01) = 0.365 J
  EXPECT_NEAR(vs.tank().energy(), 2.0 + 0.5 * (180 * 0.0025 + 200 * 0.0004 + 20 * 0.01), 1e-12);
  StiffnessOutput out;
  ASSERT_EQ(vs.update(e, 0.0, 0.001, out), Status::ok);
  EXPECT_NEAR(out.stored, 0.365, 1e-12);  // reported in the period of the grasp
  // Softened after a period's update and reported again at once (report_now): counted there,
  // not a second time by the next update.
  vs.begin_stiffening();
  for (int k = 0; k < 2000; ++k) vs.update(e, 0.0, 0.001, out);
  ASSERT_EQ(out.stiffness, p.nominal);
  const double before = out.tank_energy;
  ASSERT_EQ(vs.soften(e), Status::ok);
  vs.report_now(out);
  EXPECT_NEAR(out.stored, 0.365, 1e-12);
  EXPECT_NEAR(out.tank_energy - before, 0.365, 1e-12);
  ASSERT_EQ(vs.update(e, 0.0, 0.001, out), Status::ok);
  EXPECT_EQ(out.stored, 0.0);
  EXPECT_FALSE(out.stiffening);
  EXPECT_EQ(out.stiffness, p.compliant);  // stays compliant until begin_stiffening()
}

TEST(VariableStiffness, OneIntervalFollowsTheLinearRampWhenEnergySuffices) {
  // Full tank: eq. 4.27 allows 2·1.9/(0.1²·1) = 380 N/m/s > 200/1: one interval, linear ramp.
  VariableStiffnessParams p;
  VariableStiffness vs(p);
  EXPECT_DOUBLE_EQ(vs.rate_bound(1.9), 2 * 1.9 / (0.01 * 1.0));
  vs.soften(Vec6::Zero());
  vs.begin_stiffening();
  StiffnessOutput out;
  const double dt = 0.001;
  for (int k = 1; k <= 1000; ++k) {
    ASSERT_EQ(vs.update(Vec6::Zero(), 0.0, dt, out), Status::ok);
    if (k == 400) {
      EXPECT_NEAR(out.stiffness[0], 200.0 * 0.4, 1e-9);
      EXPECT_NEAR(out.stiffness[4], 20.0 * 0.4, 1e-9);
      EXPECT_NEAR(out.rate_bound, 380.0, 1e-9);
      EXPECT_NEAR(out.rate[0], 200.0, 1e-9);
    }
  }
  EXPECT_TRUE(vs.at_nominal());
  EXPECT_EQ(out.stiffness, p.nominal);  // exactly, not one rounding below
  EXPECT_FALSE(out.stiffening);
  EXPECT_EQ(out.intervals, 1);
}

TEST(VariableStiffness, ShortTankRaisesInStepsOfTheEq427Bound) {
  // T(0) − δ = 0.5 − 0.1 = 0.4 J, ‖x̃‖_M = 0.2: bound 2·0.4/(0.04·0.5) = 40 N/m/s over 0.5 s
  // intervals, i.e. 20 N/m per interval; zero error, so nothing is drawn and every interval
  // has the same bound: ceil(200 / 20) = 10 intervals (the rotational DOFs reach 20 in the first).
  VariableStiffnessParams p;
  p.tank.initial_state = 1.0;  // T(0) = 0.5 J
  p.max_error = 0.2;
  p.interval = 0.5;
  VariableStiffness vs(p);
  vs.soften(Vec6::Zero());
  vs.begin_stiffening();
  StiffnessOutput out;
  const double dt = 0.001;
  int steps = 0;
  for (; steps < 20000 && !vs.at_nominal(); ++steps) {
    vs.update(Vec6::Zero(), 0.0, dt, out);
    if (steps == 499) {  // end of the first interval
      EXPECT_NEAR(out.stiffness[0], 20.0, 1e-9);
      EXPECT_NEAR(out.stiffness[3], 20.0, 1e-9);
    }
  }
  EXPECT_EQ(out.intervals, 10);
  EXPECT_NEAR(steps * dt, 10 * 0.5, 1.5 * dt);
}

TEST(VariableStiffness, WaitsForEnergyBeforeTheNextInterval) {
  VariableStiffnessParams p;
  p.tank.min_energy = 0.1;
  p.tank.initial_state = std::sqrt(2 * 0.105);  // T − δ = 0.005 J < min_available 0.02
  VariableStiffness vs(p);
  vs.soften(Vec6::Zero());
  vs.begin_stiffening();
  StiffnessOutput out;
  // Dissipating 0.1 W: T − δ reaches 0.02 J after 0.15 s; no interval before (5 cm off: the
  // rest of the increase would cost ½·200·0.05² = 0.25 J, so waiting is needed).
  const double dt = 0.001;
  const Vec6 e = v6(0.05, 0, 0, 0, 0, 0);
  int first = -1;
  for (int k = 1; k <= 400; ++k) {
    vs.update(e, 0.1, dt, out);
    if (first < 0 && out.intervals == 1) first = k;
    if (first < 0) {
      ASSERT_TRUE(out.waiting);
      ASSERT_EQ(out.stiffness, p.compliant);
    }
  }
  EXPECT_NEAR(first * dt, 0.15, 1.5 * dt);
}

TEST(VariableStiffness, DoesNotWaitWhenTheRestCostsLittleAtThePresentError) {
  VariableStiffnessParams p;
  p.tank.initial_state = std::sqrt(2 * 0.11);  // T − δ = 0.01 J < min_available
  VariableStiffness vs(p);
  vs.soften(Vec6::Zero());
  vs.begin_stiffening();
  StiffnessOutput out;
  // 5 mm off: the rest of the increase costs ½·(3·200·25e-6 + ...) = 0.0075 J > 0.005 J: wait.
  const Vec6 far = v6(0.005, 0.005, 0.005, 0, 0, 0);
  for (int k = 0; k < 100; ++k) vs.update(far, 0.0, 0.001, out);
  EXPECT_TRUE(out.waiting);
  EXPECT_EQ(out.intervals, 0);
  // 1 mm off: 0.0003 J ≤ 0.005 J: the rest is planned at once, at the nominal rate.
  const Vec6 near = v6(0.001, 0.001, 0.001, 0, 0, 0);
  int k = 0;
  for (; k < 2000 && !vs.at_nominal(); ++k) vs.update(near, 0.0, 0.001, out);
  EXPECT_EQ(out.intervals, 1);
  EXPECT_NEAR(k * 0.001, p.interval, 1.5e-3);
  EXPECT_EQ(out.stiffness, p.nominal);
  EXPECT_GE(out.tank_energy, p.tank.min_energy);
}

TEST(VariableStiffness, IncreaseIsPaidExactlyAndTankNeverBelowDelta) {
  // Seeded random errors and dissipation, grasps and releases: T ≥ δ in every period; the books
  // close (T = T(0) + Σ stored − Σ drawn); every period the energy drawn equals ½ Σ Δk x̃² of
  // the stiffness change actually applied at that period's error (no energy from nowhere).
  VariableStiffnessParams p;
  p.tank.initial_state = 1.2;  // T(0) = 0.72 J: often short
  p.max_error = 0.08;
  p.interval = 0.3;
  VariableStiffness vs(p);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  StiffnessOutput out;
  double books = vs.tank().energy();
  long limited = 0;
  for (int k = 0; k < 20000; ++k) {
    if (k % 2500 == 0) {
      Vec6 e0;
      for (int i = 0; i < 6; ++i) e0[i] = 0.05 * u(rng);
      vs.soften(e0);
    }
    if (k % 2500 == 800) vs.begin_stiffening();
    Vec6 e;
    for (int i = 0; i < 6; ++i) e[i] = (i < 3 ? 0.15 : 0.3) * u(rng);  // sometimes beyond ‖x̃‖_M
    const double pd = 0.2 * (1.0 + u(rng));
    const Vec6 k_before = vs.stiffness();
    if (vs.update(e, pd, 0.001, out) == Status::limited) ++limited;
    books += out.stored - out.drawn;
    ASSERT_GE(out.tank_energy, p.tank.min_energy) << k;
    ASSERT_LE(out.tank_energy, p.tank.max_energy) << k;
    const Vec6 dk = (out.stiffness - k_before).cwiseMax(0.0);
    ASSERT_NEAR(out.drawn, 0.5 * dk.dot(e.cwiseAbs2()), 1e-12) << k;
    ASSERT_TRUE((out.stiffness.array() <= p.nominal.array()).all());
  }
  EXPECT_NEAR(vs.tank().energy(), books, 1e-9);
  EXPECT_GT(limited, 0);  // the tank did run short, so the scaling was exercised
}

TEST(VariableStiffness, BadInputChangesNothingAndNothingAllocates) {
  VariableStiffness vs(VariableStiffnessParams{});
  vs.soften(Vec6::Zero());
  vs.begin_stiffening();
  StiffnessOutput out;
  MallocGuard guard;
  for (int k = 0; k < 100; ++k) vs.update(Vec6::Constant(0.01), 1.0, 0.001, out);
  const Vec6 k_before = vs.stiffness();
  const double t_before = vs.tank().energy();
  EXPECT_EQ(vs.update(v6(kNaN, 0, 0, 0, 0, 0), 1.0, 0.001, out), Status::invalid_input);
  EXPECT_EQ(vs.update(Vec6::Zero(), -1.0, 0.001, out), Status::invalid_input);
  EXPECT_EQ(vs.update(Vec6::Zero(), 1.0, 0.0, out), Status::invalid_input);
  EXPECT_EQ(vs.update(Vec6::Zero(), std::numeric_limits<double>::infinity(), 0.001, out),
            Status::invalid_input);
  EXPECT_EQ(vs.soften(v6(kNaN, 0, 0, 0, 0, 0)), Status::invalid_input);
  EXPECT_EQ(vs.tank().energy(), t_before);
  EXPECT_TRUE((vs.stiffness().array() <= k_before.array()).all());
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
}  // namespace tandem::interaction
