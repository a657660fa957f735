#include "tandem/interaction/coaching_admittance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/so3.hpp"

namespace tandem::interaction {
namespace {

constexpr double kDt = 0.001;

Vec6 fx(double f) { return (Vec6() << f, 0, 0, 0, 0, 0).finished(); }

/// A moving reference: minimum-jerk 0.3 m along x and 0.4 rad about z over T, starting and
/// ending at rest, with its analytic velocity and acceleration.
CoachingReference min_jerk(const Pose& start, double t, double T) {
  const double s = std::clamp(t / T, 0.0, 1.0);
  const double p = s * s * s * (10 - 15 * s + 6 * s * s);
  const double dp = t < T ? (30 * s * s - 60 * s * s * s + 30 * s * s * s * s) / T : 0.0;
  const double ddp = t < T ? (60 * s - 180 * s * s + 120 * s * s * s) / (T * T) : 0.0;
  CoachingReference r;
  r.pose.position = start.position + Vec3(0.3 * p, 0, 0);
  r.pose.orientation = quat_exp(Vec3(0, 0, 0.4 * p)) * start.orientation;
  r.velocity << 0.3 * dp, 0, 0, 0, 0, 0.4 * dp;
  r.acceleration << 0.3 * ddp, 0, 0, 0, 0, 0.4 * ddp;
  return r;
}

TEST(CoachingAdmittance, TracksAMovingPoseReferenceWhenNobodyTouches) {
  // Feed-forward of x_d's velocity and acceleration (eq. 4.2 in x̃): what is left is the
  // discretisation of the inertial feed-forward, M a_ff against the mean acceleration over the
  // step, at most M j dt / K (peak jerk j = 60·0.3/0.8³ = 35 m/s³: 0.18 mm; 47 rad/s³ with
  // M = 0.5, K = 20: 1.2 mrad), two orders below the lag of the same admittance without it
  // (D v / K = 7 · 0.7 / 200 ≈ 25 mm at the peak speed).
  const Pose start{{0.4, 0.1, 0.3}, quat_exp({0.2, 0, 0})};
  CoachingAdmittance ca(CoachingAdmittanceParams{});
  ca.reset(start);
  Admittance plain([] {
    AdmittanceParams a = CoachingAdmittanceParams::default_admittance();
    a.stiffness << 200, 200, 200, 20, 20, 20;
    return a;
  }());
  plain.reset(start);
  CoachingAdmittanceOutput out;
  AdmittanceState ps;
  double max_err = 0, max_rot = 0, max_lag = 0;
  for (int k = 1; k <= 1500; ++k) {
    const CoachingReference r = min_jerk(start, k * kDt, 0.8);
    ASSERT_EQ(ca.update({Vec6::Zero(), r, false, kDt}, out), Status::ok);
    plain.set_reference(r.pose);
    plain.update(Vec6::Zero(), kDt, ps);
    max_err = std::max(max_err, (out.admittance.setpoint.position - r.pose.position).norm());
    max_rot = std::max(max_rot, orientation_error(r.pose.orientation, out.admittance.setpoint.orientation).norm());
    max_lag = std::max(max_lag, (ps.setpoint.position - r.pose.position).norm());
    ASSERT_EQ(out.phase, CoachingPhase::tracking);
  }
  EXPECT_LT(max_err, 1.0e-3 * 60 * 0.3 / std::pow(0.8, 3) / 200);
  EXPECT_LT(max_rot, 0.5 * 1.0e-3 * 60 * 0.4 / std::pow(0.8, 3) / 20);
  EXPECT_GT(max_lag, 100 * max_err);
  EXPECT_LT((out.admittance.setpoint.position - start.position - Vec3(0.3, 0, 0)).norm(), 2e-5);
}

TEST(CoachingAdmittance, BrakingDamperOfEq429ShapesTheCorrectingSpeed) {
  CoachingAdmittanceParams p;
  p.admittance.axes_enabled << 1, 1, 1, 0, 0, 0;
  CoachingAdmittance ca(p);
  ca.reset(Pose{});
  CoachingAdmittanceOutput out;
  CoachingReference r;  // the old path's point: fixed here
  // Grasp (8 N for 20 ms), then a steady 8.5 N push along x: M = 1, D = 7, B = 10: the speed
  // goes past X = 0.2 m/s, the damper switches on, and the terminal speed is F / (D + B) = 0.5.
  int k = 0;
  for (; k < 20; ++k) ca.update({fx(8.0), r, false, kDt}, out);
  ASSERT_EQ(out.phase, CoachingPhase::correcting);
  EXPECT_EQ(out.tank.stiffness, p.stiffness.compliant);
  bool saw_on = false;
  for (; k < 3000; ++k) {
    ca.update({fx(8.5), r, false, kDt}, out);
    saw_on = saw_on || out.braking;
  }
  EXPECT_TRUE(saw_on);
  EXPECT_TRUE(out.braking);
  EXPECT_NEAR(out.admittance.velocity[0], 8.5 / 17.0, 1e-4);
  EXPECT_DOUBLE_EQ(out.damping[0], 17.0);
  // Between X·D = 1.4 N and X·(D + B) = 3.4 N eq. 4.29 switches B at the threshold: with 2.5 N
  // the speed slides along X = 0.2 m/s (the damping averages to F / X = 12.5 N·s/m).
  double sum = 0;
  for (int j = 0; j < 3000; ++j) {
    ca.update({fx(2.5), r, false, kDt}, out);
    if (j >= 2000) sum += out.admittance.velocity[0];
  }
  EXPECT_NEAR(sum / 1000.0, 0.2, 5e-4);  // measured 0.11 mm/s off: the switching's ripple
  // Slow guiding (1 N: terminal 1/7 m/s < X): the damper is off.
  for (int j = 0; j < 3000; ++j) ca.update({fx(1.0), r, false, kDt}, out);
  EXPECT_FALSE(out.braking);
  EXPECT_NEAR(out.admittance.velocity[0], 1.0 / 7.0, 1e-4);
}

TEST(CoachingAdmittance, StiffnessReturnsToNominalAfterRelease) {
  CoachingAdmittanceParams p;
  CoachingAdmittance ca(p);
  ca.reset(Pose{});
  CoachingAdmittanceOutput out;
  CoachingReference r;
  int grasps = 0, releases = 0, rejoins = 0;
  auto step = [&](const Vec6& F, bool on_path) {
    ASSERT_TRUE(usable(ca.update({F, r, on_path, kDt}, out)));
    grasps += out.events.grasped;
    releases += out.events.released;
    rejoins += out.events.rejoined;
  };
  for (int k = 0; k < 600; ++k) step(fx(6.0), false);
  ASSERT_EQ(out.phase, CoachingPhase::correcting);
  for (int k = 0; k < 260; ++k) step(Vec6::Zero(), false);
  ASSERT_EQ(releases, 1);
  ASSERT_EQ(out.phase, CoachingPhase::rejoining);
  // The caller now follows a joined path from the release point: here it stays there.
  r.pose = out.release_pose;
  for (int k = 0; k < 1100; ++k) step(Vec6::Zero(), true);
  EXPECT_EQ(rejoins, 1);
  EXPECT_EQ(grasps, 1);
  EXPECT_EQ(out.phase, CoachingPhase::tracking);
  EXPECT_EQ(out.tank.stiffness, p.stiffness.nominal);
  EXPECT_GE(out.tank.tank_energy, p.stiffness.tank.min_energy);
  EXPECT_EQ(ca.corrections(), 1);
}

/// Storage W = H + T of Proposition 2 for a fixed reference (x̃̇ = ẋ), translation only.
double storage(const CoachingAdmittanceParams& p, const CoachingAdmittanceOutput& o) {
  const Vec3 v = o.admittance.velocity.head<3>(), e = o.error.head<3>();
  return 0.5 * v.dot(p.admittance.inertia.head<3>().cwiseProduct(v)) +
         0.5 * e.dot(o.tank.stiffness.head<3>().cwiseProduct(e)) + o.tank.tank_energy;
}

TEST(CoachingAdmittance, PassiveThroughGraspsAndReleases) {
  // Eq. 4.17 in discrete time: with damping and spring implicit in the velocity, one step
  // obeys ΔW ≤ F·v⁺ dt exactly (ΔH = F·v⁺ dt − D v⁺² dt − ½ K v⁺² dt² − ½ M Δv², and the tank
  // stores at most D v⁺² dt and pays exactly for every stiffness increase). Seeded random
  // pushes with grasps, releases far from the reference (large x̃: the stiffness increase
  // really costs energy) and a small tank. The same pushes on the same admittance whose
  // stiffness is simply switched back at the release (no tank) must break the inequality, so
  // the test can fail.
  CoachingAdmittanceParams p;
  p.admittance.axes_enabled << 1, 1, 1, 0, 0, 0;
  p.stiffness.tank.initial_state = 1.0;  // T(0) = 0.5 J
  p.stiffness.interval = 0.3;
  auto push = [](std::mt19937_64& rng, int k, Vec3& dir) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int cycle = k % 4000;  // 1.5 s pushing, then 2.5 s hands off
    if (cycle == 0) dir = Vec3(u(rng), u(rng), 0.3 * u(rng)).normalized();
    Vec6 F = Vec6::Zero();
    if (cycle < 1500) F.head<3>() = (9.0 + 3.0 * u(rng)) * dir;
    return F;
  };
  {
    std::mt19937_64 rng(7);
    CoachingAdmittance ca(p);
    ca.reset(Pose{});
    CoachingAdmittanceOutput out;
    CoachingReference r;
    out.tank.stiffness = p.stiffness.nominal;
    out.tank.tank_energy = ca.stiffness().tank().energy();
    double W = storage(p, out), worst_excess = -1e300, min_tank = 1e300;
    int releases = 0;
    Vec3 dir = Vec3::UnitX();
    for (int k = 0; k < 12000; ++k) {
      const Vec6 F = push(rng, k, dir);
      ASSERT_TRUE(usable(ca.update({F, r, true, kDt}, out)));
      releases += out.events.released;
      const Vec3 v = out.admittance.velocity.head<3>();
      const double W_new = storage(p, out);
      worst_excess = std::max(worst_excess, W_new - W - F.head<3>().dot(v) * kDt);
      W = W_new;
      min_tank = std::min(min_tank, out.tank.tank_energy);
      ASSERT_GE(out.tank.tank_energy, p.stiffness.tank.min_energy);
    }
    EXPECT_EQ(releases, 3);
    EXPECT_LT(worst_excess, 1e-12);
    EXPECT_LT(min_tank, 0.2);  // the tank was really used
  }
  {
    std::mt19937_64 rng(7);
    AdmittanceParams ap = p.admittance;
    Admittance naive(ap);
    naive.reset(Pose{});
    AdmittanceState st;
    Vec6 k_now = p.stiffness.nominal;
    double worst_excess = -1e300;
    Vec3 dir = Vec3::UnitX();
    auto H = [&](const Vec6& kk) {
      const Vec3 v = st.velocity.head<3>(), e = st.setpoint.position;
      return 0.5 * v.dot(ap.inertia.head<3>().cwiseProduct(v)) +
             0.5 * e.dot(kk.head<3>().cwiseProduct(e));
    };
    double W = H(k_now);
    for (int k = 0; k < 12000; ++k) {
      const Vec6 F = push(rng, k, dir);
      const int cycle = k % 4000;
      const Vec6 k_used = k_now;
      naive.set_stiffness(k_used);
      naive.update(F, kDt, st);
      // Compliant while pushed, nominal again 0.25 s after: what the tank-based one does,
      // without paying for it.
      k_now = cycle < 1750 ? p.stiffness.compliant : p.stiffness.nominal;
      const Vec3 v = st.velocity.head<3>();
      const double W_new = H(k_now);
      worst_excess = std::max(worst_excess, W_new - W - F.head<3>().dot(v) * kDt);
      W = W_new;
    }
    EXPECT_GT(worst_excess, 0.05);  // ½ K x̃² created at a release
  }
}

TEST(CoachingAdmittance, ShortTankKeepsTheBrakingDamperUntilTheStiffnessIsBack) {
  CoachingAdmittanceParams p;
  p.admittance.axes_enabled << 1, 1, 1, 0, 0, 0;
  p.stiffness.tank.initial_state = std::sqrt(0.6);  // T(0) = 0.3 J
  p.stiffness.tank.max_energy = 0.6;  // T̄: at most 0.5 J above δ, whatever the correction dissipates
  CoachingAdmittance ca(p);
  ca.reset(Pose{});
  CoachingAdmittanceOutput out;
  CoachingReference r;
  // A fast correction (braking on), released about 0.13 m from the (fixed) reference: raising
  // K by 200 N/m there costs ½·200·0.13² = 1.7 J, three times what the tank can hold.
  for (int k = 0; k < 320; ++k) ca.update({fx(9.0), r, true, kDt}, out);
  ASSERT_TRUE(out.braking);
  for (int k = 0; k < 251; ++k) ca.update({Vec6::Zero(), r, true, kDt}, out);
  ASSERT_EQ(out.phase, CoachingPhase::rejoining);
  EXPECT_GT(out.error[0], 0.12);
  long braking_below_nominal = 0, periods_below_nominal = 0, limited = 0;
  for (int k = 0; k < 20000 && out.phase != CoachingPhase::tracking; ++k) {
    const bool below = !ca.stiffness().at_nominal();
    limited += ca.update({Vec6::Zero(), r, true, kDt}, out) == Status::limited;
    if (below) {
      ++periods_below_nominal;
      braking_below_nominal += out.braking;
    }
    ASSERT_GE(out.tank.tank_energy, p.stiffness.tank.min_energy);
  }
  EXPECT_GT(out.tank.intervals, 1);  // raised in steps, waiting for energy
  EXPECT_GT(periods_below_nominal, 1000);
  EXPECT_EQ(braking_below_nominal, periods_below_nominal);
  EXPECT_EQ(limited, 0);  // eq. 4.27 is conservative: the plan never asked for more than there was
  EXPECT_EQ(out.phase, CoachingPhase::tracking);
  EXPECT_EQ(out.tank.stiffness, p.stiffness.nominal);
  ca.update({Vec6::Zero(), r, true, kDt}, out);
  EXPECT_FALSE(out.braking);  // tracking again
}

TEST(CoachingAdmittance, BadInputHoldsAndNothingAllocates) {
  CoachingAdmittance ca(CoachingAdmittanceParams{});
  ca.reset(Pose{});
  CoachingAdmittanceOutput out;
  CoachingReference r;
  MallocGuard guard;
  for (int k = 0; k < 3000; ++k) {  // grasp, push, release, rejoin: every transition
    const Vec6 F = k < 1000 ? fx(7.0) : Vec6::Zero();
    ca.update({F, r, k > 2000, kDt}, out);
  }
  const Pose held = out.admittance.setpoint;
  const CoachingPhase phase = out.phase;
  Vec6 bad = fx(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(ca.update({bad, r, false, kDt}, out), Status::invalid_input);
  EXPECT_EQ(out.admittance.setpoint.position, held.position);
  EXPECT_EQ(out.admittance.velocity.norm(), 0.0);
  EXPECT_EQ(out.phase, phase);
  CoachingReference rb = r;
  rb.pose.orientation.coeffs() << 0, 0, 0, 2;  // not unit
  EXPECT_EQ(ca.update({Vec6::Zero(), rb, false, kDt}, out), Status::invalid_input);
  rb = r;
  rb.velocity[4] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ca.update({Vec6::Zero(), rb, false, kDt}, out), Status::invalid_input);
  EXPECT_EQ(ca.update({Vec6::Zero(), r, false, 0.0}, out), Status::invalid_input);
  EXPECT_TRUE(out.admittance.setpoint.position.allFinite());
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
}  // namespace tandem::interaction
