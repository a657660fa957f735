#include "tandem/safety/cartesian_pd.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/so3.hpp"

namespace tandem::safety {
namespace {

TEST(CartesianPd, DefaultsAreTable61) {
  const CartesianPdParams p;
  EXPECT_EQ(p.kp, (Vec6() << 20, 20, 20, 10, 10, 10).finished());
  EXPECT_EQ(p.kd, (Vec6() << 20, 20, 20, 10, 10, 10).finished());
  CartesianPdParams bad;
  bad.kd[4] = -1.0;
  EXPECT_THROW(CartesianPd{bad}, ConfigError);
}

TEST(CartesianPd, IsEq621) {
  const CartesianPd pd(CartesianPdParams{});
  CartesianReference ref;
  ref.pose.position = Vec3(0.5, 0.1, 0.3);
  ref.pose.orientation = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
  ref.twist << 0.1, 0, 0, 0, 0, 0.2;
  Pose X;
  X.position = Vec3(0.48, 0.1, 0.31);
  const Vec6 twist = (Vec6() << 0.05, 0.01, 0, 0, 0, 0).finished();
  Vec6 a;
  ASSERT_EQ(pd.update(ref, X, twist, a), Status::ok);
  // Position rows by hand: K_P (x_ref - x) + K_D (ẋ_ref - ẋ).
  EXPECT_NEAR(a[0], 20 * 0.02 + 20 * 0.05, 1e-12);
  EXPECT_NEAR(a[1], 20 * 0.0 + 20 * -0.01, 1e-12);
  EXPECT_NEAR(a[2], 20 * -0.01, 1e-12);
  // Orientation rows: a rotation of 0.2 rad about x still to go.
  EXPECT_NEAR(a[3], 10 * 0.2, 1e-12);
  EXPECT_NEAR(a[4], 0.0, 1e-12);
  EXPECT_NEAR(a[5], 10 * 0.2, 1e-12);
}

TEST(CartesianPd, ClosedLoopDoubleIntegratorConvergesToTheReference) {
  // ẍ = ẍ_des on a free double integrator in SE(3): the error decays like the characteristic
  // roots of s² + K_D s + K_P (slowest root of s² + 10 s + 10: -1.13/s).
  const CartesianPd pd(CartesianPdParams{});
  CartesianReference ref;
  ref.pose.position = Vec3(0.4, -0.2, 0.5);
  ref.pose.orientation = Quat(Eigen::AngleAxisd(1.0, Vec3(1, 2, 3).normalized()));
  Pose X;
  Vec6 v = Vec6::Zero();
  const double dt = 1e-3;
  for (int k = 0; k < 8000; ++k) {
    Vec6 a;
    ASSERT_EQ(pd.update(ref, X, v, a), Status::ok);
    v += a * dt;
    X = integrate_twist(X, Twist::from_vector(v), dt);
  }
  // exp(-1.13 * 8) ~ 1e-4 of 1.1: measured 2.07e-4 (the slow root's mode starts above the
  // initial error); 2x that.
  EXPECT_LT(pose_error(ref.pose, X).norm(), 4e-4);
}

TEST(CartesianPd, NanGivesZeroAndDoesNotAllocate) {
  const CartesianPd pd(CartesianPdParams{});
  CartesianReference ref;
  Pose X;
  Vec6 v = Vec6::Zero();
  v[2] = std::numeric_limits<double>::quiet_NaN();
  Vec6 a = Vec6::Ones();
  EXPECT_EQ(pd.update(ref, X, v, a), Status::invalid_input);
  EXPECT_EQ(a, Vec6::Zero());
  v.setZero();
  MallocGuard g;
  const Status s = pd.update(ref, X, v, a);
  EXPECT_EQ(g.count(), 0);
  EXPECT_EQ(s, Status::ok);
}

}  // namespace
}  // namespace tandem::safety
