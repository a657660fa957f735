#include "tandem/interaction/passivity_monitor.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/interaction/admittance.hpp"
#include "tandem/interaction/inertia_adaptation.hpp"

namespace tandem::interaction {
namespace {

constexpr double kLoopDt = 0.001;  // s

// Independent truth for the monitor alone: a free mass (d = 0) under a constant force, stepped
// by the backward-Euler admittance. v_k = k F dt / m, so E_in = Σ F v_k dt = F² dt² N(N+1)/(2m),
// H = ½ m v_N² = F² dt² N²/(2m): the margin is the integrator's own loss F² dt² N/(2m).
TEST(PassivityMonitor, FreeMassUnderConstantForceHasTheClosedFormMargin) {
  AdmittanceParams ap;
  ap.inertia << 2, 2, 2, 0.1, 0.1, 0.1;
  ap.damping.setZero();
  ap.axes_enabled << 1, 0, 0, 0, 0, 0;
  Admittance adm(ap);
  adm.reset(Pose::identity());
  PassivityMonitor mon;
  mon.reset(Vec6::Zero(), ap.inertia, 0.0);
  Vec6 F = Vec6::Zero();
  F[0] = 3.0;
  const int N = 1000;
  AdmittanceState st;
  for (int k = 0; k < N; ++k) {
    adm.update(F, kLoopDt, st);
    ASSERT_TRUE(mon.add(F, st.velocity, ap.inertia, 0.0, kLoopDt));
  }
  const double c = F[0] * F[0] * kLoopDt * kLoopDt / (2 * ap.inertia[0]);
  EXPECT_NEAR(mon.port_energy(), c * N * (N + 1.0), 1e-12);
  EXPECT_NEAR(mon.storage(), c * N * double(N), 1e-12);
  EXPECT_NEAR(mon.margin(), c * N, 1e-12);
  EXPECT_EQ(mon.violations(), 0);
}

// An energy that appears from nowhere (the storage jumps with no port energy) is a violation;
// so is a tank that grows by itself, and a NaN.
TEST(PassivityMonitor, FlagsEnergyFromNowhere) {
  PassivityMonitor mon;
  const Vec6 M = Vec6::Ones();
  mon.reset(Vec6::Zero(), M, 1.0);
  Vec6 v = Vec6::Zero();
  EXPECT_TRUE(mon.add(Vec6::Zero(), v, M, 1.0, kLoopDt));
  v[0] = 1e-3;  // ½ · 1 kg · 1e-6 = 5e-7 J, far above the 1e-12 J tolerance
  EXPECT_FALSE(mon.add(Vec6::Zero(), v, M, 1.0, kLoopDt));
  EXPECT_EQ(mon.first_violation(), 1);
  mon.reset(Vec6::Zero(), M, 1.0);
  EXPECT_FALSE(mon.add(Vec6::Zero(), Vec6::Zero(), M, 1.0 + 1e-6, kLoopDt));
  EXPECT_FALSE(mon.add(Vec6::Constant(std::nan("")), Vec6::Zero(), M, 1.0, kLoopDt));
  EXPECT_EQ(mon.violations(), 2);
  PassivityMonitorParams bad;
  bad.relative_tolerance = -1;
  EXPECT_THROW(PassivityMonitor{bad}, ConfigError);
}

struct LoopResult {
  PassivityMonitor correct, wrong_sign;
  double exact_gap = 0;       ///< max over k of |margin − (integrator loss + last step's P_D dt)|
  double drawn = 0;           ///< J drawn from the tank in all
  double max_inertia = 0;     ///< kg
  long adaptations = 0, scaled = 0, limited = 0;
  double min_tank = 1e9;
  long allocations = 0;
};

// The admittance the tank guards and Algorithm 1 under a seeded random wrench (smooth pushes
// plus noise, the operator stiffening in bursts that raise ψ above ε). The loop order is the
// guiding controller's: adaptation (between two admittance steps, at the velocity of the last
// one), then the admittance step with the new M, D. Two monitors read the same port signals:
// one the tank as it is, one a tank with the wrong sign on P_M (it gains what it should pay).
LoopResult run_loop(InertiaAdaptationParams p, AdmittanceParams ap, unsigned seed, int steps, double force) {
  ap.inertia = p.inertia;
  ap.damping = p.damping;
  Admittance adm(ap);
  adm.reset(Pose::identity());
  InertiaAdaptation a(p);
  LoopResult r;
  const double T0 = a.tank().energy();
  r.correct.reset(Vec6::Zero(), p.inertia, T0);
  r.wrong_sign.reset(Vec6::Zero(), p.inertia, T0);
  double T_wrong = T0, loss = 0;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 6.3);
  Vec6 ph;
  for (int j = 0; j < 6; ++j) ph[j] = phase(rng);
  InertiaAdaptationOutput out;
  AdmittanceState st;
  MallocGuard guard;
  for (int k = 1; k <= steps; ++k) {
    const double t = k * kLoopDt;
    const bool burst = std::fmod(t, 2.0) > 0.5 && std::fmod(t, 2.0) < 0.9;
    const double psi = burst ? 2.0 * p.threshold : 0.1 * p.threshold;
    Vec6 F;
    for (int j = 0; j < 6; ++j) {
      const double scale = j < 3 ? force : 0.1 * force;
      F[j] = scale * (std::sin((7.0 + j) * t + ph[j]) + (burst ? 0.8 : 0.2) * noise(rng));
    }
    const Vec6 v_prev = adm.state().velocity;
    a.update(psi, v_prev, kLoopDt, out);
    adm.set_inertia_damping(out.inertia, out.damping);
    adm.update(F, kLoopDt, st);
    r.correct.add(F, st.velocity, out.inertia, out.tank_energy, kLoopDt);
    T_wrong += out.stored + out.drawn;  // the wrong sign: P_M stored instead of drawn
    r.wrong_sign.add(F, st.velocity, out.inertia, T_wrong, kLoopDt);
    // The discrete claim (docs, "Discrete passivity"): everything but the backward-Euler loss
    // ½ Δvᵀ M Δv and the dissipation of the step not yet stored is accounted for.
    const Vec6 dv = st.velocity - v_prev;
    loss += 0.5 * dv.dot(out.inertia.cwiseProduct(dv));
    const double pending = st.velocity.dot(out.damping.cwiseProduct(st.velocity)) * kLoopDt;
    r.exact_gap = std::max(r.exact_gap, std::abs(r.correct.margin() - (loss + pending)));
    r.drawn += out.drawn;
    r.max_inertia = std::max(r.max_inertia, out.inertia.head<3>().maxCoeff());
    r.adaptations += out.adapted;
    r.scaled += out.scaled;
    r.limited += out.draw_limited;
    r.min_tank = std::min(r.min_tank, out.tank_energy);
  }
  r.allocations = guard.count();
  return r;
}

AdmittanceParams unbounded() {
  AdmittanceParams ap;
  ap.max_linear_velocity = 1e3;  // no clamp: the exact identity has no clamp term
  ap.max_angular_velocity = 1e3;
  return ap;
}

InertiaAdaptationParams big_tank(const std::string& draw) {
  InertiaAdaptationParams p;
  p.tank_draw = draw;
  p.tank.max_energy = 1e3;  // never full: nothing is let go by φ, so the identity is exact
  return p;
}

// Eq. (3.24) holds at every period with the actual draw, over seeded random wrenches, and the
// discrete storage H + T equals the port energy minus the integrator's loss and the pending
// step's dissipation (to 1e-9 J): the tank is charged exactly ½ ẋᵀ S ẋ per step S.
TEST(PassivityMonitor, ActualDrawIsPassiveAndExactInDiscreteTime) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const LoopResult r = run_loop(big_tank("actual"), unbounded(), seed, 8000, 25.0);
    EXPECT_EQ(r.correct.violations(), 0) << "seed " << seed << ", first at " << r.correct.first_violation();
    EXPECT_LT(r.exact_gap, 1e-9) << "seed " << seed;
    // Not vacuous: the inertia grew and the tank paid for it.
    EXPECT_GT(r.adaptations, 100) << "seed " << seed;
    EXPECT_GT(r.max_inertia, 1.5) << "seed " << seed;
    EXPECT_GT(r.drawn, 0.1) << "seed " << seed;
    EXPECT_EQ(r.limited, 0);
    EXPECT_EQ(r.allocations, 0);
  }
}

// The same port signals with a tank of the wrong sign fail the check.
TEST(PassivityMonitor, AWrongSignTankFails) {
  const LoopResult r = run_loop(big_tank("actual"), unbounded(), 1, 8000, 25.0);
  ASSERT_EQ(r.correct.violations(), 0);
  EXPECT_GT(r.wrong_sign.violations(), 1000);
  EXPECT_LT(r.wrong_sign.worst_margin(), -0.1);  // J: the draws counted twice the wrong way
}

// The worst-case draw pays more than the increase injects: passive, with a larger margin.
TEST(PassivityMonitor, WorstCaseDrawIsPassiveWithMoreMargin) {
  const LoopResult actual = run_loop(big_tank("actual"), unbounded(), 2, 8000, 25.0);
  const LoopResult worst = run_loop(big_tank("worst_case"), unbounded(), 2, 8000, 25.0);
  EXPECT_EQ(worst.correct.violations(), 0);
  EXPECT_GT(worst.drawn, actual.drawn);
}

// Velocities above X̄ (here X̄ = 0.2 m/s, reached within the first bursts) make the actual cost of
// a line-9 step exceed T − δ: the step is scaled to fit, counted, and the tank stays ≥ δ; with
// the admittance's velocity clamp active (defaults) the loop stays passive too.
TEST(PassivityMonitor, StepsScaledWhenTheVelocityExceedsTheBoundStayPassive) {
  InertiaAdaptationParams p;
  p.velocity_bounds << 0.2, 0.2, 0.2, 1, 1, 1;
  p.max_increase << 5, 5, 5, 0.5, 0.5, 0.5;  // line 9 then sizes by the tank, not by m̄
  const LoopResult r = run_loop(p, AdmittanceParams{}, 4, 8000, 40.0);
  EXPECT_GT(r.scaled, 0);
  EXPECT_EQ(r.limited, 0);
  EXPECT_GE(r.min_tank, p.tank.min_energy);
  EXPECT_EQ(r.correct.violations(), 0) << "first at " << r.correct.first_violation();
}

}  // namespace
}  // namespace tandem::interaction
