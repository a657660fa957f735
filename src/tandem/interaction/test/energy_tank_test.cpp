#include "tandem/interaction/energy_tank.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/numbers.hpp"

namespace tandem::interaction {
namespace {

/// Kahan-compensated sum, so the test's own bookkeeping adds no rounding worth 1e-12.
struct KahanSum {
  double sum = 0.0, c = 0.0;
  void add(double x) {
    const double y = x - c;
    const double t = sum + y;
    c = (t - sum) - y;
    sum = t;
  }
};

TEST(EnergyTank, DefaultsAreTheThesisValues) {
  EnergyTank tank(EnergyTankParams{});
  EXPECT_DOUBLE_EQ(tank.energy(), 2.0);  // z(0)²/2 with z(0) = 2
  EXPECT_DOUBLE_EQ(tank.state(), 2.0);
  EXPECT_DOUBLE_EQ(tank.available(), 1.9);  // T − δ, δ = 0.1 J
  EXPECT_TRUE(tank.storing_enabled());
  EXPECT_TRUE(tank.drawing_enabled());
}

TEST(EnergyTank, RejectsInconsistentParameters) {
  auto make = [](double lo, double hi, double z0) {
    EnergyTankParams p;
    p.min_energy = lo;
    p.max_energy = hi;
    p.initial_state = z0;
    EnergyTank t(p);
  };
  EXPECT_NO_THROW(make(0.1, 2.0, 2.0));             // T(0) = T̄ is allowed
  EXPECT_THROW(make(0.5, 5.0, 1.0), ConfigError);   // T(0) = δ: not > δ
  EXPECT_THROW(make(0.1, 5.0, 3.2), ConfigError);   // T(0) = 5.12 > T̄
  EXPECT_THROW(make(5.0, 1.0, 1.2), ConfigError);   // δ > T̄
  EXPECT_THROW(make(0.0, 5.0, 2.0), ConfigError);   // δ must be > 0
  EXPECT_THROW(make(0.1, 5.0, -2.0), ConfigError);  // z(0) > 0
  EXPECT_THROW(make(0.1, kNaN, 2.0), ConfigError);
}

TEST(EnergyTank, ConstantStorageMatchesTheZDynamicsOfEq314) {
  // Independent truth: integrate ż = (φ/z) P_D (eq. 3.14) itself with RK4; the tank integrates
  // Ṫ = φ P_D (eq. 3.19). Both must give z(t) = √(z0² + 2 P t) below T̄.
  EnergyTank tank(EnergyTankParams{});
  const double P = 1.5, dt = 1e-3;
  double z = 2.0;
  auto f = [P](double zz) { return P / zz; };
  double stored = 0.0;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(tank.store(P, dt, stored), Status::ok);
    const double k1 = f(z), k2 = f(z + 0.5 * dt * k1), k3 = f(z + 0.5 * dt * k2),
                 k4 = f(z + dt * k3);
    z += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR(tank.energy(), 2.0 + P * 1.0, 1e-12);
  EXPECT_NEAR(tank.state(), z, 1e-9);
  EXPECT_NEAR(tank.state(), std::sqrt(4.0 + 2.0 * P), 1e-12);
}

TEST(EnergyTank, GatingFillsToTheTopAndEmptiesToTheBottomExactly) {
  EnergyTank tank(EnergyTankParams{});
  double stored = -1, granted = -1;
  // φ gating: 10 W for 1 s would bring 12 J; only 3 J fit.
  EXPECT_EQ(tank.store(10.0, 1.0, stored), Status::limited);
  EXPECT_DOUBLE_EQ(stored, 3.0);
  EXPECT_DOUBLE_EQ(tank.energy(), 5.0);
  EXPECT_FALSE(tank.storing_enabled());
  EXPECT_EQ(tank.store(1.0, 0.01, stored), Status::limited);  // full: energy let go
  EXPECT_EQ(stored, 0.0);
  EXPECT_DOUBLE_EQ(tank.energy(), 5.0);
  // A feasible draw is granted in full.
  EXPECT_EQ(tank.draw(1.0, granted), Status::ok);
  EXPECT_DOUBLE_EQ(granted, 1.0);
  EXPECT_DOUBLE_EQ(tank.energy(), 4.0);
  EXPECT_TRUE(tank.storing_enabled());
  // γ gating: 100 J requested, only T − δ = 3.9 J granted.
  EXPECT_EQ(tank.draw(100.0, granted), Status::limited);
  EXPECT_DOUBLE_EQ(granted, 3.9);
  EXPECT_DOUBLE_EQ(tank.energy(), 0.1);
  EXPECT_FALSE(tank.drawing_enabled());
  EXPECT_DOUBLE_EQ(tank.available(), 0.0);
  EXPECT_EQ(tank.draw(0.5, granted), Status::limited);  // empty: nothing can be drawn
  EXPECT_EQ(granted, 0.0);
  EXPECT_EQ(tank.draw(0.0, granted), Status::ok);  // asking for nothing is fine
  EXPECT_EQ(granted, 0.0);
  // Storing works again from the bottom, drawing after that too.
  EXPECT_EQ(tank.store(2.0, 0.5, stored), Status::ok);
  EXPECT_DOUBLE_EQ(stored, 1.0);
  EXPECT_TRUE(tank.drawing_enabled());
  EXPECT_EQ(tank.draw(0.25, granted), Status::ok);
  EXPECT_DOUBLE_EQ(tank.energy(), 0.85);
  tank.reset();
  EXPECT_DOUBLE_EQ(tank.energy(), 2.0);
}

TEST(EnergyTank, InvalidInputsStoreAndGrantNothing) {
  EnergyTank tank(EnergyTankParams{});
  double stored = -1, granted = -1;
  for (double p : {kNaN, kInf, -kInf, -1.0, -1e-300}) {
    stored = -1;
    EXPECT_EQ(tank.store(p, 0.001, stored), Status::invalid_input) << p;
    EXPECT_EQ(stored, 0.0);
  }
  for (double dt : {kNaN, kInf, -0.001}) {
    stored = -1;
    EXPECT_EQ(tank.store(1.0, dt, stored), Status::invalid_input) << dt;
    EXPECT_EQ(stored, 0.0);
  }
  for (double e : {kNaN, kInf, -kInf, -0.5}) {
    granted = -1;
    EXPECT_EQ(tank.draw(e, granted), Status::invalid_input) << e;
    EXPECT_EQ(granted, 0.0);
  }
  EXPECT_EQ(tank.energy(), 2.0);
  // Finite but overflowing P·dt is simply capped.
  EXPECT_EQ(tank.store(1e308, 10.0, stored), Status::limited);
  EXPECT_DOUBLE_EQ(stored, 3.0);
  EXPECT_DOUBLE_EQ(tank.energy(), 5.0);
}

TEST(EnergyTank, RandomSequencesKeepTheBoundsAndConserveEnergy) {
  for (std::uint64_t seed : {1u, 2u, 3u, 42u}) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    EnergyTankParams p;
    EnergyTank tank(p);
    const double T0 = tank.energy();
    KahanSum sum_stored, sum_granted, net;
    int full_hits = 0, empty_hits = 0, invalid = 0;
    for (int k = 0; k < 10000; ++k) {
      const double before = tank.energy();
      double stored = 0.0, granted = 0.0;
      const double kind = u(rng);
      if (kind < 0.45) {  // ordinary dissipation, 0..20 W over 1..10 ms
        const double P = 20.0 * u(rng), dt = 0.001 + 0.009 * u(rng);
        const Status s = tank.store(P, dt, stored);
        EXPECT_TRUE(s == Status::ok || s == Status::limited);
        EXPECT_LE(stored, P * dt);
        if (s == Status::limited) ++full_hits;
      } else if (kind < 0.5) {  // huge dissipation, up to 1e300 W
        const double P = std::pow(10.0, 300.0 * u(rng));
        if (tank.store(P, 0.001, stored) == Status::limited) ++full_hits;
        EXPECT_LE(stored, P * 0.001);
      } else if (kind < 0.93) {  // ordinary request, 0..0.2 J
        const double E = 0.2 * u(rng);
        const Status s = tank.draw(E, granted);
        EXPECT_TRUE(s == Status::ok || s == Status::limited);
        EXPECT_LE(granted, E);
        if (s == Status::limited) ++empty_hits;
      } else if (kind < 0.98) {  // huge request, up to 1e300 J
        const double E = std::pow(10.0, 300.0 * u(rng));
        if (tank.draw(E, granted) == Status::limited) ++empty_hits;
        EXPECT_LE(granted, E);
      } else {  // garbage
        const double bad = u(rng) < 0.5 ? kNaN : -1.0;
        EXPECT_EQ(u(rng) < 0.5 ? tank.store(bad, 0.001, stored) : tank.draw(bad, granted),
                  Status::invalid_input);
        EXPECT_EQ(tank.energy(), before);
        ++invalid;
      }
      EXPECT_GE(stored, 0.0);
      EXPECT_GE(granted, 0.0);
      // The bounds, at every step.
      ASSERT_GE(tank.energy(), p.min_energy) << "seed " << seed << " step " << k;
      ASSERT_LE(tank.energy(), p.max_energy) << "seed " << seed << " step " << k;
      ASSERT_NEAR(tank.energy() - before, stored - granted, 1e-15) << "step " << k;
      sum_stored.add(stored);
      sum_granted.add(granted);
      net.add(stored - granted);
    }
    EXPECT_NEAR(tank.energy(), T0 + net.sum, 1e-12) << "seed " << seed;
    EXPECT_NEAR(tank.energy(), T0 + (sum_stored.sum - sum_granted.sum), 1e-12) << "seed " << seed;
    // The sequence really exercised both gates (else the bounds above prove nothing).
    EXPECT_GT(full_hits, 50) << "seed " << seed;
    EXPECT_GT(empty_hits, 50) << "seed " << seed;
    EXPECT_GT(invalid, 50) << "seed " << seed;
  }
}

TEST(EnergyTank, StoreAndDrawDoNotAllocate) {
  EnergyTank tank(EnergyTankParams{});
  double stored = 0, granted = 0, acc = 0;
  MallocGuard g;
  for (int k = 0; k < 1000; ++k) {
    tank.store(3.0, 0.001, stored);
    tank.draw(0.004, granted);
    tank.store(kNaN, 0.001, stored);
    acc += tank.energy() + tank.state() + tank.available();
  }
  EXPECT_EQ(g.count(), 0);
  EXPECT_GT(acc, 0.0);
}

}  // namespace
}  // namespace tandem::interaction
