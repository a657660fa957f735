#include "tandem/motion/dmp.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"
#include "tandem/core/numbers.hpp"

namespace tandem::motion {
namespace {

// Minimum-jerk profile s(u) = 10u³ − 15u⁴ + 6u⁵ on [0, 1].

struct Demo {
  std::vector<double> t;
  MatX y;
};

// Two DOFs: a minimum-jerk reach plus a bump, over `duration` s sampled every dt.
Demo reach_demo(double duration = 2.0, double dt = 0.002) {
  Demo d;
  const int m = static_cast<int>(std::lround(duration / dt)) + 1;
  d.y.resize(m, 2);
  for (int k = 0; k < m; ++k) {
    const double t = k * dt;
    const double u = t / duration;
    d.t.push_back(t);
    d.y(k, 0) = 0.1 + 0.4 * minimum_jerk_shape(u);
    d.y(k, 1) = -0.2 + 0.1 * minimum_jerk_shape(u) + 0.05 * std::sin(M_PI * u) * std::sin(M_PI * u);
  }
  return d;
}

// Largest absolute difference between a rollout and the demo at the demo's time stamps (the
// rollout runs at the same dt, so sample k of one is time t[k] of the other).
double max_error(const DmpTrajectory& r, const Demo& d) {
  double e = 0.0;
  for (Eigen::Index k = 0; k < d.y.rows() && k < r.y.rows(); ++k)
    e = std::max(e, (r.y.row(k) - d.y.row(k)).cwiseAbs().maxCoeff());
  return e;
}

TEST(DmpBasis, CentresEquallySpacedInTimeWidthsFromSpacingFeaturesSumToPhase) {
  const DmpBasis b(12, 4.0, 1.0);
  const double tau = 3.0;
  for (int i = 0; i < 12; ++i) {
    EXPECT_NEAR(b.centers()[i], b.phase(i * tau / 11.0, tau), 1e-15);
    const double d =
        i < 11 ? b.centers()[i] - b.centers()[i + 1] : b.centers()[10] - b.centers()[11];
    EXPECT_NEAR(b.widths()[i], 1.0 / (d * d), 1e-9 * b.widths()[i]);
  }
  VecX phi(12);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const double x = u(rng);
    b.features(x, phi);
    EXPECT_NEAR(phi.sum(), x, 1e-12);  // normalised: Σ x ψ_i / Σ ψ = x
    EXPECT_GE(phi.minCoeff(), 0.0);
  }
  EXPECT_THROW(DmpBasis(1, 4.0, 1.0), ConfigError);
  EXPECT_THROW(DmpBasis(10, 0.0, 1.0), ConfigError);
}

TEST(DmpDifferentiate, ExactForQuadraticsOnANonUniformGrid) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> h(0.001, 0.01);
  std::vector<double> t{0.3};
  for (int k = 1; k < 40; ++k) t.push_back(t.back() + h(rng));
  MatX y(40, 2);
  for (int k = 0; k < 40; ++k) {
    y(k, 0) = 1.0 - 2.0 * t[k] + 3.0 * t[k] * t[k];
    y(k, 1) = -0.5 * t[k] * t[k];
  }
  MatX yd, ydd;
  differentiate(t, y, yd, ydd);
  for (int k = 0; k < 40; ++k) {
    EXPECT_NEAR(yd(k, 0), -2.0 + 6.0 * t[k], 1e-8);
    EXPECT_NEAR(yd(k, 1), -t[k], 1e-8);
    EXPECT_NEAR(ydd(k, 0), 6.0, 1e-5);
    EXPECT_NEAR(ydd(k, 1), -1.0, 1e-5);
  }
}

TEST(Dmp, RelearnsTheTrajectoryOfAKnownDmp) {
  // Truth: a DMP with seeded random weights; learn its rollout back.
  DmpParams p;
  p.basis_count = 20;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 20.0);
  MatX w(20, 3);
  for (int i = 0; i < w.size(); ++i) w(i) = n(rng);
  const Dmp truth(p, w, Vec3(0.1, 0.2, 0.3), Vec3(0.5, -0.1, 0.3), 1.5);
  const DmpTrajectory r = truth.rollout(0.001);
  Demo d{r.t, r.y};
  const Dmp learned(p, d.t, d.y);
  const double amp = (r.y.colwise().maxCoeff() - r.y.colwise().minCoeff()).maxCoeff();
  EXPECT_LT(max_error(learned.rollout(0.001), d), 2e-3 * amp);
  EXPECT_NEAR(learned.tau(), 1.5, 1e-12);
  EXPECT_LT((learned.goal() - r.y.bottomRows<1>().transpose()).norm(), 1e-15);
}

TEST(Dmp, ReproducesAMinimumJerkDemonstrationWithBothRegressions) {
  const Demo d = reach_demo();
  for (const char* reg : {"ridge", "locally_weighted"}) {
    DmpParams p;
    p.regression = reg;
    const Dmp dmp(p, d.t, d.y);
    const double e = max_error(dmp.rollout(0.002), d);
    // Ridge: 1 mm on a 0.4 m reach; LWR (independent local fits) is coarser.
    EXPECT_LT(e, std::string(reg) == "ridge" ? 1e-3 : 5e-3) << reg;
    const DmpTrajectory longer = dmp.rollout(0.002, 2.0);
    EXPECT_LT((longer.y.bottomRows<1>().transpose() - dmp.goal()).norm(), 1e-4) << reg;
    EXPECT_LT(longer.yd.bottomRows<1>().norm(), 1e-3) << reg;
  }
}

TEST(Dmp, DurationChangeReplaysTheSamePathSlower) {
  const Demo d = reach_demo();
  DmpParams p;
  Dmp dmp(p, d.t, d.y);
  const DmpTrajectory r1 = dmp.rollout(0.001);
  ASSERT_EQ(dmp.set_duration(4.0), Status::ok);
  const DmpTrajectory r2 = dmp.rollout(0.001);
  ASSERT_EQ(r2.size(), 2 * r1.size() - 1);
  double e = 0.0, ev = 0.0;
  for (std::size_t k = 0; k < r1.size(); ++k) {
    const auto a = static_cast<Eigen::Index>(k);
    const auto b = static_cast<Eigen::Index>(2 * k);
    e = std::max(e, (r2.y.row(b) - r1.y.row(a)).cwiseAbs().maxCoeff());
    ev = std::max(ev, (2.0 * r2.yd.row(b) - r1.yd.row(a)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(e, 2e-6);   // integration error only (the system is a function of t/τ)
  EXPECT_LT(ev, 2e-5);  // velocities halve
}

TEST(Dmp, ShiftingStartAndGoalTogetherShiftsTheRolloutExactly) {
  const Demo d = reach_demo();
  Dmp dmp(DmpParams{}, d.t, d.y);
  const DmpTrajectory r1 = dmp.rollout(0.002);
  const VecX shift = (VecX(2) << 0.1, -0.07).finished();
  ASSERT_EQ(dmp.reset(dmp.start() + shift, dmp.start_velocity()), Status::ok);
  ASSERT_EQ(dmp.set_goal(dmp.goal() + shift), Status::ok);
  const DmpTrajectory r2 = dmp.rollout(0.002);
  for (Eigen::Index k = 0; k < r1.y.rows(); ++k)
    EXPECT_LT((r2.y.row(k) - r1.y.row(k) - shift.transpose()).norm(), 1e-12);
}

TEST(Dmp, GoalChangeConvergesAndGoalMinusStartScalingScalesTheShape) {
  const Demo d = reach_demo();
  DmpParams p;
  p.scaling = "goal_minus_start";
  Dmp dmp(p, d.t, d.y);
  ASSERT_EQ(dmp.reset(dmp.start()), Status::ok);  // at rest (the linearity needs ẏ0 = 0 too)
  const DmpTrajectory r1 = dmp.rollout(0.002);
  // g' = y0 + k (g − y0) with k = 1.5 on DOF 0 only: that DOF scales about the start by k
  // (the system is linear in (y − y0, g − y0, f)), the other is unchanged.
  VecX g = dmp.goal();
  g[0] = dmp.start()[0] + 1.5 * (g[0] - dmp.start()[0]);
  ASSERT_EQ(dmp.set_goal(g), Status::ok);
  const DmpTrajectory r2 = dmp.rollout(0.002, 2.0);
  for (Eigen::Index k = 0; k < r1.y.rows(); ++k) {
    EXPECT_NEAR(r2.y(k, 0) - dmp.start()[0], 1.5 * (r1.y(k, 0) - dmp.start()[0]), 1e-12);
    EXPECT_NEAR(r2.y(k, 1), r1.y(k, 1), 1e-12);
  }
  EXPECT_LT((r2.y.bottomRows<1>().transpose() - g).norm(), 1e-4);
}

TEST(Dmp, ConstantCouplingShiftsTheEquilibriumByCOverAlphaBeta) {
  const Demo d = reach_demo();
  DmpParams p;
  Dmp dmp(p, d.t, d.y);
  const VecX c = (VecX(2) << 3.0, -1.5).finished();
  for (int k = 0; k < 8000; ++k) ASSERT_EQ(dmp.step(0.001, c), Status::ok);
  const VecX expected = dmp.goal() + c / (p.alpha_z * p.beta_z);
  EXPECT_LT((dmp.position() - expected).norm(), 1e-6);
}

TEST(Dmp, MidpointIntegrationIsSecondOrder) {
  // Reference: the same DMP integrated with 1e-5 s steps.
  const Demo d = reach_demo();
  DmpParams fine;
  fine.integration_step = 1e-5;
  const Dmp ref(fine, d.t, d.y);
  auto end_error = [&](double h) {
    DmpParams p;
    p.integration_step = h;
    Dmp dmp(p, ref.weights(), ref.start(), ref.goal(), ref.tau());
    Dmp r(fine, ref.weights(), ref.start(), ref.goal(), ref.tau());
    for (int k = 0; k < 100; ++k) {  // 1 s in 10 ms calls
      dmp.step(0.01);
      r.step(0.01);
    }
    return (dmp.position() - r.position()).norm();
  };
  const double e1 = end_error(0.01);
  const double e2 = end_error(0.005);
  EXPECT_GT(e1 / e2, 3.0);  // ≈ 4 for a second-order method
  EXPECT_LT(e1 / e2, 5.0);
  EXPECT_LT(end_error(0.001), 1e-6);
}

TEST(Dmp, ReproducesASegmentCutFromAMovingPathIncludingItsEndVelocity) {
  // y = 0.1 sin(2t) on [0.4, 1.4]: starts and ends moving (a γ segment of a corrected path).
  Demo d;
  for (int k = 0; k <= 500; ++k) d.t.push_back(0.4 + k * 0.002);
  d.y.resize(501, 1);
  for (int k = 0; k <= 500; ++k) d.y(k, 0) = 0.1 * std::sin(2.0 * d.t[k]);
  DmpParams p;
  p.basis_count = 25;
  const Dmp dmp(p, d.t, d.y);
  EXPECT_NEAR(dmp.start_velocity()[0], 0.2 * std::cos(0.8), 1e-5);
  const DmpTrajectory r = dmp.rollout(0.002);
  EXPECT_LT(max_error(r, d), 2e-4);
  EXPECT_NEAR(r.yd(500, 0), 0.2 * std::cos(2.8), 5e-3);
}

TEST(Dmp, RejectsBadDemonstrationsWithClearMessages) {
  const Demo d = reach_demo(1.0, 0.01);  // 101 samples
  DmpParams p;
  auto message = [&](const std::vector<double>& t, const MatX& y) -> std::string {
    try {
      Dmp dmp(p, t, y);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  p.basis_count = 200;  // more basis functions than samples
  EXPECT_NE(message(d.t, d.y).find("at least 200 samples"), std::string::npos) << message(d.t, d.y);
  p.basis_count = 30;
  std::vector<double> t = d.t;
  t[40] = t[38];
  EXPECT_NE(message(t, d.y).find("t[40]"), std::string::npos);
  EXPECT_NE(message(t, d.y).find("monotonic"), std::string::npos);
  MatX y = d.y;
  y(57, 1) = kNaN;
  EXPECT_NE(message(d.t, y).find("sample[57]"), std::string::npos);
  y = d.y;
  y(3, 0) = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(d.t, y).find("NaN/Inf"), std::string::npos);
  t = d.t;
  t[10] = kNaN;
  EXPECT_NE(message(t, d.y).find("t[10]"), std::string::npos);
  const std::vector<double> same(d.t.size(), 1.0);  // zero duration: stamps do not increase
  EXPECT_NE(message(same, d.y).find("monotonic"), std::string::npos);
  t = d.t;
  t.pop_back();
  EXPECT_NE(message(t, d.y).find("one time stamp per sample"), std::string::npos);
  try {
    Dmp dmp(p, MatX::Zero(30, 2), VecX::Zero(2), VecX::Ones(2), 0.0);
    ADD_FAILURE() << "zero duration accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("duration > 0"), std::string::npos) << e.what();
  }
  p.alpha_z = -1.0;
  EXPECT_THROW(Dmp(p, d.t, d.y), ConfigError);
}

TEST(Dmp, RealTimeCallsRejectBadInputKeepTheStateAndDoNotAllocate) {
  const Demo d = reach_demo();
  Dmp dmp(DmpParams{}, d.t, d.y);
  const VecX c = VecX::Zero(2);
  const VecX g = dmp.goal();
  const VecX s = dmp.start();
  VecX bad = g;
  bad[1] = kNaN;
  const VecX wrong = VecX::Zero(3);
  dmp.step(0.1);
  const VecX before = dmp.position();
  const double t_before = dmp.time();
  {
    MallocGuard guard;
    EXPECT_EQ(dmp.step(kNaN), Status::invalid_input);
    EXPECT_EQ(dmp.step(0.0), Status::invalid_input);
    EXPECT_EQ(dmp.step(-0.001), Status::invalid_input);
    EXPECT_EQ(dmp.step(0.001, bad), Status::invalid_input);
    EXPECT_EQ(dmp.step(0.001, wrong), Status::invalid_input);
    EXPECT_EQ(dmp.set_goal(bad), Status::invalid_input);
    EXPECT_EQ(dmp.set_duration(0.0), Status::invalid_input);
    EXPECT_EQ(dmp.reset(bad), Status::invalid_input);
    EXPECT_EQ(guard.count(), 0);
  }
  EXPECT_EQ(dmp.position(), before);
  EXPECT_EQ(dmp.time(), t_before);
  EXPECT_EQ(dmp.goal(), g);
  {
    MallocGuard guard;
    for (int k = 0; k < 100; ++k) {
      EXPECT_EQ(dmp.step(0.001), Status::ok);
      EXPECT_EQ(dmp.step(0.001, c), Status::ok);
    }
    EXPECT_EQ(dmp.step(0.0035), Status::ok);  // sub-stepped
    EXPECT_EQ(dmp.set_goal(g), Status::ok);
    EXPECT_EQ(dmp.set_duration(2.5), Status::ok);
    EXPECT_EQ(dmp.reset(s), Status::ok);
    EXPECT_EQ(dmp.reset(s, c), Status::ok);
    EXPECT_EQ(guard.count(), 0);
  }
  EXPECT_TRUE(dmp.position().allFinite());
}

TEST(Dmp, RolloutFromCurrentContinuesTheRunningMovement) {
  const Demo d = reach_demo();
  Dmp dmp(DmpParams{}, d.t, d.y);
  const DmpTrajectory whole = dmp.rollout(0.001);
  for (int k = 0; k < 700; ++k) dmp.step(0.001);
  const DmpTrajectory rest = dmp.rollout_from_current(0.001, dmp.tau());
  ASSERT_EQ(rest.size(), whole.size() - 700);
  EXPECT_NEAR(rest.t.front(), 0.7, 1e-12);
  for (std::size_t k = 0; k < rest.size(); ++k)
    EXPECT_LT(
        (rest.y.row(static_cast<Eigen::Index>(k)) - whole.y.row(static_cast<Eigen::Index>(k + 700)))
            .norm(),
        1e-12);
  EXPECT_TRUE(dmp.rollout_from_current(0.001, 0.1).t.empty());
  EXPECT_THROW(dmp.rollout(0.0), ConfigError);
}

}  // namespace
}  // namespace tandem::motion
