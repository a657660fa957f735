#include "tandem/prediction/minimum_jerk.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::prediction {
namespace {

TEST(MinimumJerk, ShapeHasTheBoundaryConditionsOfEq55) {
  EXPECT_DOUBLE_EQ(minimum_jerk_shape(0.0), 0.0);
  EXPECT_DOUBLE_EQ(minimum_jerk_shape(1.0), 1.0);
  EXPECT_NEAR(minimum_jerk_shape(0.5), 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(minimum_jerk_shape(-0.3), 0.0);  // clamped: at rest before t_i
  EXPECT_DOUBLE_EQ(minimum_jerk_shape(1.7), 1.0);   // and after t_f
  // Zero velocity and acceleration at both ends; peak speed 15/8 at τ = 1/2 (closed form).
  const double h = 1e-4;
  auto d1 = [&](double t) {
    return (minimum_jerk_shape(t + h) - minimum_jerk_shape(t - h)) / (2 * h);
  };
  auto d2 = [&](double t) {
    return (minimum_jerk_shape(t + h) - 2 * minimum_jerk_shape(t) + minimum_jerk_shape(t - h)) /
           (h * h);
  };
  EXPECT_NEAR(d1(h), 0.0, 1e-6);
  EXPECT_NEAR(d1(1 - h), 0.0, 1e-6);
  for (double t : {0.01, 0.3, 0.99})  // s'' = 60τ − 180τ² + 120τ³, 0 at both ends
    EXPECT_NEAR(d2(t), 60 * t - 180 * t * t + 120 * t * t * t, 1e-5);
  EXPECT_NEAR(d1(0.5), 1.875, 1e-6);
  // The polynomial of the dev-notes (the printed eq. 5.5 has a sign lost).
  for (double t : {0.1, 0.3, 0.77})
    EXPECT_NEAR(minimum_jerk_shape(t),
                10 * std::pow(t, 3) - 15 * std::pow(t, 4) + 6 * std::pow(t, 5), 1e-14);
}

TEST(MinimumJerk, BrentFindsTheMinimumOfSmoothFunctions) {
  int evals = 0;
  double fx = 0;
  bool conv = false;
  const double x = brent_minimize([](double t) { return (t - 2.0) * (t - 2.0) + 1.0; }, 0.0, 5.0,
                                  1e-8, 100, fx, evals, conv);
  EXPECT_TRUE(conv);
  EXPECT_NEAR(x, 2.0, 1e-7);
  EXPECT_NEAR(fx, 1.0, 1e-12);
  EXPECT_LT(evals, 20);
  const double y =
      brent_minimize([](double t) { return std::cos(t); }, 2.0, 4.5, 1e-9, 100, fx, evals, conv);
  EXPECT_NEAR(y, M_PI, 1e-7);
  // Minimum at the bound.
  const double z = brent_minimize([](double t) { return t; }, 1.0, 2.0, 1e-6, 100, fx, evals, conv);
  EXPECT_NEAR(z, 1.0, 1e-5);
}

/// Noise-free samples of a minimum-jerk movement from x_i that ends on the robot at t_f.
struct Synthetic {
  std::vector<double> t;
  std::vector<Vec3> x;
};
Synthetic movement(const RobotTrajectory& robot, const Vec3& x_i, double t_i, double t_f,
                   int samples, double dt) {
  Synthetic s;
  const Vec3 x_f = robot.position(t_f);
  for (int k = 0; k < samples; ++k) {
    s.t.push_back(t_i + k * dt);
    s.x.push_back(minimum_jerk_position(x_i, x_f, t_i, t_f, s.t.back()));
  }
  return s;
}

TEST(MinimumJerk, FitRecoversTheFinalTimeWithinOnePercentOnNoiseFreeMovements) {
  EllipsePath robot(EllipsePathParams{});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> dur(0.5, 1.5), pos(-0.3, 0.3), t0(0.0, 12.0);
  const double dt = 1.0 / 30.0;
  MinJerkFitParams p;
  double worst = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    const double T = dur(rng), ti = t0(rng);
    const Vec3 x_i = Vec3(1.0, 0.2, 0.05) + Vec3(pos(rng), pos(rng), 0.3 * pos(rng));
    for (int n : {12, 20, 30}) {  // observed samples: part of the movement or all of it
      const Synthetic s = movement(robot, x_i, ti, ti + T, n, dt);
      const MinJerkFit f = fit_minimum_jerk(s.t.data(), s.x.data(), n, x_i, ti, robot, p);
      ASSERT_NE(f.status, Status::invalid_input);
      const double rel = std::abs(f.final_time - (ti + T)) / T;
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 0.01) << "trial " << trial << " n " << n << " T " << T;
      // Tighter than the 1 %: within Brent's tolerance on t_f (1e-4 s; measured worst 1.7e-5 s
      // over the 180 fits), and the residual RMS (measured worst 1.3e-5 m) within 7x of that.
      EXPECT_LT(std::abs(f.final_time - (ti + T)), p.tolerance) << "trial " << trial << " n " << n;
      EXPECT_LT(f.rms, 1e-4);
      EXPECT_NEAR((f.final_position - robot.position(f.final_time)).norm(), 0.0, 1e-12);
    }
  }
  RecordProperty("worst_relative_tf_error", std::to_string(worst));
}

TEST(MinimumJerk, RmsAndCostAreThoseOfEq56) {
  // Independent truth: the cost recomputed by hand at the fitted t_f, and a brute-force scan
  // that must not find a lower cost.
  SampledTrajectory robot({0.0, 10.0}, {Vec3(0.5, 0.0, 0.3), Vec3(0.5, 0.3, 0.3)});
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.01);
  Synthetic s = movement(robot, Vec3(1, 0.3, 0), 1.0, 1.9, 25, 1.0 / 30.0);
  for (auto& x : s.x) x += Vec3(noise(rng), noise(rng), noise(rng));
  MinJerkFitParams p;
  const MinJerkFit f = fit_minimum_jerk(s.t.data(), s.x.data(), 25, s.x[0], 1.0, robot, p);
  double c = 0.0;
  for (int k = 0; k < 25; ++k)
    c += 0.5 * (minimum_jerk_position(s.x[0], robot.position(f.final_time), 1.0, f.final_time,
                                      s.t[static_cast<std::size_t>(k)]) -
                s.x[static_cast<std::size_t>(k)])
                   .squaredNorm();
  EXPECT_NEAR(f.cost, c, 1e-12);
  EXPECT_NEAR(f.rms, std::sqrt(2 * c / 25), 1e-12);
  for (double tf = 1.0 + p.min_duration; tf <= 1.0 + p.max_duration; tf += 1e-3)
    EXPECT_GE(minimum_jerk_cost(s.t.data(), s.x.data(), 25, s.x[0], 1.0, tf, robot),
              f.cost - 1e-12);
}

TEST(MinimumJerk, FitIsAllocationFreeAndRejectsBadInput) {
  EllipsePath robot(EllipsePathParams{});
  Synthetic s = movement(robot, Vec3(1, 0, 0), 0.0, 1.0, 30, 1.0 / 30.0);
  MinJerkFitParams p;
  MinJerkFit f;
  {
    MallocGuard g;
    f = fit_minimum_jerk(s.t.data(), s.x.data(), 30, s.x[0], 0.0, robot, p);
    EXPECT_EQ(g.count(), 0);
  }
  EXPECT_EQ(f.status, Status::ok);
  s.x[3].x() = std::nan("");
  EXPECT_EQ(fit_minimum_jerk(s.t.data(), s.x.data(), 30, s.x[0], 0.0, robot, p).status,
            Status::invalid_input);
  EXPECT_EQ(fit_minimum_jerk(s.t.data(), s.x.data(), 0, s.x[0], 0.0, robot, p).status,
            Status::invalid_input);
  p.max_duration = 0.2;  // < min_duration
  EXPECT_THROW(validate(p), ConfigError);
}

TEST(RobotTrajectory, SampledInterpolatesHoldsAndWraps) {
  SampledTrajectory once({0.0, 1.0, 2.0}, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 2, 0)});
  EXPECT_NEAR((once.position(0.5) - Vec3(0.5, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((once.position(1.25) - Vec3(1, 0.5, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((once.position(-3) - Vec3(0, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((once.position(9) - Vec3(1, 2, 0)).norm(), 0, 1e-15);
  SampledTrajectory loop({0.0, 1.0, 2.0}, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0)}, true);
  EXPECT_NEAR((loop.position(2.5) - Vec3(0.5, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((loop.position(-0.5) - Vec3(0.5, 0, 0)).norm(), 0, 1e-12);
  EXPECT_THROW(SampledTrajectory({0.0, 0.0}, {Vec3::Zero(), Vec3::Zero()}), ConfigError);
  EXPECT_THROW(SampledTrajectory({0.0}, {Vec3::Zero()}), ConfigError);
  EllipsePath e(EllipsePathParams{});
  EXPECT_NEAR((e.position(0.0) - e.position(12.0)).norm(), 0.0, 1e-12);  // period
}

}  // namespace
}  // namespace tandem::prediction
