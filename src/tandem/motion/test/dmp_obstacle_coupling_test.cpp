#include "tandem/motion/dmp_obstacle_coupling.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"

namespace tandem::motion {
namespace {

// Straight 0.6 m reach along x in 2 s (at z = 0.3).
Dmp straight_reach() {
  std::vector<double> t;
  MatX y(501, 3);
  for (int k = 0; k <= 500; ++k) {
    t.push_back(k * 0.004);
    y.row(k) = Vec3(0.2 + 0.6 * minimum_jerk_shape(k / 500.0), 0.0, 0.3).transpose();
  }
  return Dmp(DmpParams{}, t, y);
}

double clearance(const DmpTrajectory& r, const Vec3& o) {
  double d = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < r.y.rows(); ++k)
    d = std::min(d, (r.y.row(k).transpose() - o).norm());
  return d;
}

TEST(ObstacleCoupling, TermIsVelocityTurnedAwayFromTheObstacleWithHoffmannsMagnitude) {
  const ObstacleCoupling c(ObstacleCouplingParams{});
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Vec3 y(n(rng), n(rng), n(rng));
    const Vec3 v(n(rng), n(rng), n(rng));
    const Vec3 o = y + Vec3(n(rng), n(rng), n(rng));
    Vec3 p = Vec3::Zero();
    ASSERT_EQ(c.evaluate(y, v, o, p), Status::ok);
    const Vec3 d = o - y;
    const double phi = std::acos(d.dot(v) / (d.norm() * v.norm()));
    EXPECT_NEAR(p.norm(), 1000.0 * v.norm() * phi * std::exp(-20.0 / M_PI * phi),
                1e-9 * (1.0 + p.norm()));
    EXPECT_NEAR(p.dot(v), 0.0, 1e-9 * (1.0 + p.norm() * v.norm()));  // R v ⟂ v
    EXPECT_LE(p.dot(d), 1e-9);                                       // away from the obstacle
    EXPECT_NEAR(p.dot(d.cross(v)), 0.0, 1e-9 * (1.0 + p.norm()));    // in the plane of v, o − y
  }
  Vec3 p = Vec3::Ones();
  EXPECT_EQ(c.evaluate(Vec3::Zero(), Vec3::Zero(), Vec3::UnitX(), p), Status::ok);
  EXPECT_EQ(p, Vec3::Zero());  // at rest
  EXPECT_EQ(c.evaluate(Vec3::Zero(), Vec3::UnitX(), -Vec3::UnitX(), p), Status::ok);
  EXPECT_NEAR(p.norm(), 1000.0 * M_PI * std::exp(-20.0), 1e-12);  // behind: φ = π, ≈ 6.5e-6
  // Straight ahead (r = 0): deterministic axis, swerve within the xy plane.
  EXPECT_EQ(c.evaluate(Vec3::Zero(), Vec3::UnitX(), 2.0 * Vec3::UnitX(), p), Status::ok);
  EXPECT_EQ(p, Vec3::Zero());  // φ = 0: φ e^(−βφ) = 0
  EXPECT_EQ(c.evaluate(Vec3::Zero(), Vec3::UnitX(), Vec3(2.0, 1e-14, 0.0), p), Status::ok);
  EXPECT_NEAR(p.z(), 0.0, 1e-12);
  Vec3 nan_in(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  {
    MallocGuard guard;
    EXPECT_EQ(c.evaluate(nan_in, Vec3::UnitX(), Vec3::UnitY(), p), Status::invalid_input);
    EXPECT_EQ(p, Vec3::Zero());
    const Vec3 obstacles[2] = {Vec3(1.0, 0.2, 0.0), Vec3(1.0, -0.3, 0.1)};
    EXPECT_EQ(c.evaluate(Vec3::Zero(), Vec3::UnitX(), obstacles, 2, p), Status::ok);
    EXPECT_EQ(guard.count(), 0);
  }
  EXPECT_THROW(ObstacleCoupling(ObstacleCouplingParams{1000.0, 0.0, 0.0}), ConfigError);
}

TEST(ObstacleCoupling, RolloutAvoidsAnObstacleOnThePathAndReturnsToTheGoal) {
  const Dmp dmp = straight_reach();
  const ObstacleCoupling c(ObstacleCouplingParams{});
  // 1 cm to the left and 5 mm to the right of the straight path. (Exactly on it, φ = 0 is an
  // unstable equilibrium of the steering term: it never acts; any noise breaks the symmetry.)
  for (const Vec3& o : {Vec3(0.5, 0.01, 0.3), Vec3(0.5, -0.005, 0.3)}) {
    const DmpTrajectory free = dmp.rollout(0.001, 1.0);
    const DmpTrajectory avoided = rollout_with_obstacles(dmp, c, {o}, 0.001, 1.0);
    const double d_free = clearance(free, o);
    const double d_avoid = clearance(avoided, o);
    // Length of path that deviates by more than 1 mm from the uncoupled rollout.
    double changed = 0.0;
    for (Eigen::Index k = 1; k < avoided.y.rows(); ++k)
      if ((avoided.y.row(k) - free.y.row(k)).norm() > 1e-3)
        changed += (avoided.y.row(k) - avoided.y.row(k - 1)).norm();
    std::printf(
        "[ numbers  ] obstacle at y = %.3f: clearance %.1f mm without, %.1f mm with the "
        "coupling term; %.0f mm of path changed\n",
        o.y(), 1e3 * d_free, 1e3 * d_avoid, 1e3 * changed);
    EXPECT_LT(d_free, 0.011);
    EXPECT_GT(d_avoid, 0.03);
    EXPECT_LT((avoided.y.bottomRows<1>().transpose() - dmp.goal()).norm(), 1e-3);
    EXPECT_LT(avoided.yd.bottomRows<1>().norm(), 1e-2);
  }
  EXPECT_THROW(rollout_with_obstacles(dmp, c, {}, 0.0), ConfigError);
}

}  // namespace
}  // namespace tandem::motion
