#include "tandem/interaction/inertia_adaptation.hpp"

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::interaction {
namespace {

Vec6 velocity_at(double t) {
  Vec6 v;
  v << 0.8 * std::sin(31 * t), 0.5 * std::cos(27 * t), 0.2 * std::sin(13 * t), 2 * std::sin(40 * t), 0, 0;
  return v;
}

// The O(1) accumulator equals eq. (3.38)'s explicit sum over all detections, and every
// passivity invariant of Algorithm 1 holds at every step, for both tank draws.
TEST(InertiaAdaptation, MatchesTheExplicitSumAndKeepsTheTankAboveDelta) {
  for (const char* draw : {"actual", "worst_case"}) {
    InertiaAdaptationParams p;
    p.tank_draw = draw;
    InertiaAdaptation a(p);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double dt = 0.001;
    struct Increase {
      double t;
      Vec6 s;
    };
    std::vector<Increase> increases;
    InertiaAdaptationOutput out;
    Vec6 prev = p.inertia;
    for (int k = 1; k <= 20000; ++k) {
      const double t = k * dt;
      // Bursts of oscillation (ψ above ε) between quiet periods.
      const bool burst = std::fmod(t, 5.0) > 1.0 && std::fmod(t, 5.0) < 1.6;
      const double psi = burst ? 0.5 + u(rng) : 0.1 * u(rng);
      const double before = a.tank().energy();
      const Vec6 v = velocity_at(t);
      // Stored at most: the last step's dissipation (the first call has no last step) plus,
      // with the actual draw, what the forgetting takes out of ½ vᵀ M v.
      const Vec6 D_prev = p.damping.cwiseQuotient(p.inertia).cwiseProduct(prev);
      const double decay = std::pow(p.forgetting, dt / p.forgetting_time_unit);
      const double refund = std::string(draw) == "actual" ? 0.5 * (1 - decay) * v.cwiseProduct(v).dot(prev - p.inertia) : 0.0;
      const double stored_at_most = (k > 1 ? v.dot(D_prev.cwiseProduct(v)) * dt : 0.0) + refund;
      ASSERT_EQ(a.update(psi, v, dt, out), Status::ok);
      ASSERT_LE(out.stored, stored_at_most + 1e-12);
      ASSERT_GE(a.tank().energy(), p.tank.min_energy - 1e-12) << "t = " << t;
      // Constant damping-to-inertia ratio (eq. 3.39).
      for (int j = 0; j < 6; ++j) ASSERT_NEAR(out.damping[j] / out.inertia[j], p.damping[j] / p.inertia[j], 1e-12);
      const Vec6 decayed = p.inertia + (prev - p.inertia) * decay;
      const Vec6 s = out.inertia - decayed;
      if (out.adapted) {
        increases.push_back({t, s});
        double worst = 0;
        for (int j = 0; j < 6; ++j) {
          ASSERT_GE(s[j], -1e-12);
          ASSERT_LE(s[j], p.max_increase[j] + 1e-12);  // eq. (3.35)
          worst += 0.5 * s[j] * p.velocity_bounds[j] * p.velocity_bounds[j];
        }
        // Line 9 sizes the step by X̄: its worst-case cost fits what the tank had (eq. 3.33).
        ASSERT_LE(worst, before + out.stored - p.tank.min_energy + 1e-12) << "energy bound of eq. (3.33)";
      } else {
        ASSERT_LT(s.cwiseAbs().maxCoeff(), 1e-12) << "the inertia only grows at a detection";
      }
      // Eq. (3.38), summed explicitly.
      Vec6 M = p.inertia;
      for (const auto& inc : increases) M += inc.s * std::pow(p.forgetting, (t - inc.t) / p.forgetting_time_unit);
      ASSERT_LT((M - out.inertia).cwiseAbs().maxCoeff(), 1e-9) << "t = " << t;
      prev = out.inertia;
    }
    EXPECT_GT(increases.size(), 100u) << draw;
    EXPECT_GT((prev - p.inertia).maxCoeff(), 0.0) << draw;
    EXPECT_EQ(a.limited_draws(), 0) << draw;
  }
}

// At rest an inertia step injects nothing (½ ẋᵀ S ẋ = 0): the actual draw takes nothing from
// the tank, the worst-case draw takes line 9's ½ Σ s_j X̄_j² — with one DOF weighted, exactly
// the α = 1 share 2 (T − δ) / X̄² · X̄² / 2 = T − δ, or ½ m̄ X̄² when m̄ caps it.
TEST(InertiaAdaptation, AStepAtRestIsFreeWithTheActualDrawOnly) {
  for (const char* draw : {"actual", "worst_case"}) {
    InertiaAdaptationParams p;
    p.tank_draw = draw;
    p.weights << 1, 0, 0, 0, 0, 0;
    p.velocity_bounds << 2.0, 2.5, 2.5, 24, 24, 24;
    p.max_increase << 0.25, 0.5, 0.5, 0.005, 0.005, 0.005;  // ½ · 0.25 · 4 = 0.5 J < T − δ = 1.9 J
    InertiaAdaptation a(p);
    InertiaAdaptationOutput out;
    const double T0 = a.tank().energy();
    for (int k = 0; k < 5; ++k) a.update(1.0, Vec6::Zero(), 0.001, out);  // one interval of 4.5 ms
    ASSERT_TRUE(out.adapted) << draw;
    EXPECT_NEAR(out.inertia[0] - p.inertia[0], 0.25, 1e-12) << draw;
    if (std::string(draw) == "actual") {
      EXPECT_DOUBLE_EQ(a.tank().energy(), T0);
    } else {
      EXPECT_NEAR(T0 - a.tank().energy(), 0.5, 1e-12);
    }
  }
  InertiaAdaptationParams bad;
  bad.tank_draw = "average";
  EXPECT_THROW(InertiaAdaptation{bad}, ConfigError);
}

// A fading increase gives its energy back with the actual draw: at constant velocity v on one
// DOF, the tank gains ½ v² (M_before − M_after) over and above the damping's v² D dt.
TEST(InertiaAdaptation, ForgettingReturnsTheEnergyOfTheDecrease) {
  InertiaAdaptationParams p;
  p.weights << 1, 0, 0, 0, 0, 0;
  p.damping.setZero();  // no P_D: what the tank gains is the refund alone
  InertiaAdaptation a(p);
  InertiaAdaptationOutput out;
  for (int k = 0; k < 5; ++k) a.update(1.0, Vec6::Zero(), 0.001, out);  // a free step at rest
  const double M_peak = out.inertia[0], T_peak = a.tank().energy();
  Vec6 v = Vec6::Zero();
  v[0] = 0.7;
  for (int k = 0; k < 2000; ++k) a.update(0.0, v, 0.001, out);  // 2 s calm, the step fades
  const double expected = 0.5 * 0.7 * 0.7 * (M_peak - out.inertia[0]);
  EXPECT_GT(expected, 0.03);  // m̄ = 0.5 kg, 0.98^20 left after 2 s: ½ · 0.49 · 0.5 · 0.33 J
  EXPECT_NEAR(a.tank().energy() - T_peak, expected, 1e-10);
}

TEST(InertiaAdaptation, ReturnsToTheNominalInertiaOnceCalm) {
  InertiaAdaptationParams p;
  InertiaAdaptation a(p);
  InertiaAdaptationOutput out;
  for (int k = 0; k < 500; ++k) a.update(1.0, velocity_at(0.001 * k), 0.001, out);  // 0.5 s of oscillation
  const double peak = (out.inertia - p.inertia).maxCoeff();
  EXPECT_GT(peak, 0.1);
  for (int k = 0; k < 30000; ++k) a.update(0.0, Vec6::Zero(), 0.001, out);  // 30 s calm
  // β = 0.98 per 0.1 s: 0.98^300 = 0.0023 of the peak remains.
  EXPECT_LT((out.inertia - p.inertia).maxCoeff(), 0.003 * peak);
}

TEST(InertiaAdaptation, AnEmptyTankGrantsNothing) {
  InertiaAdaptationParams p;
  p.tank.initial_state = std::sqrt(2 * 0.1000001);  // T(0) just above δ
  InertiaAdaptation a(p);
  InertiaAdaptationOutput out;
  for (int k = 0; k < 100; ++k) a.update(1.0, Vec6::Zero(), 0.001, out);  // nothing dissipated
  EXPECT_LT((out.inertia - p.inertia).maxCoeff(), 1e-5);
  EXPECT_GE(a.tank().energy(), p.tank.min_energy);
}

TEST(InertiaAdaptation, BadInputAndNoAllocation) {
  InertiaAdaptation a(InertiaAdaptationParams{});
  InertiaAdaptationOutput out;
  MallocGuard guard;
  for (int k = 0; k < 1000; ++k) a.update(k % 7 == 0 ? 1.0 : 0.0, velocity_at(0.001 * k), 0.001, out);
  EXPECT_EQ(a.update(std::nan(""), Vec6::Zero(), 0.001, out), Status::invalid_input);
  EXPECT_EQ(a.update(0.0, Vec6::Zero(), 0.0, out), Status::invalid_input);
  EXPECT_TRUE(out.inertia.allFinite());
  EXPECT_EQ(guard.count(), 0);
  InertiaAdaptationParams bad;
  bad.weights << 0.5, 0.5, 0.5, 0, 0, 0;
  EXPECT_THROW(InertiaAdaptation{bad}, ConfigError);
}

}  // namespace
}  // namespace tandem::interaction
