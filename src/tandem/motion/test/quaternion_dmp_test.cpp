#include "tandem/motion/quaternion_dmp.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"
#include "tandem/core/so3.hpp"

namespace tandem::motion {
namespace {

double angle_between(const Quat& a, const Quat& b) { return quat_log(a * b.conjugate()).norm(); }

// Smooth 3-D orientation path from rest to rest: a start orientation turned about a changing
// axis.
std::vector<Quat> orientation_demo(const std::vector<double>& t, double duration) {
  const Quat q_s = quat_exp(Vec3(0.3, -0.2, 0.5));
  std::vector<Quat> q;
  for (double tk : t) {
    const double u = tk / duration;
    const double s = std::sin(M_PI * u);
    const Vec3 r(0.8 * minimum_jerk_shape(u), 0.4 * s * s,
                 -0.6 * minimum_jerk_shape(u) * minimum_jerk_shape(u));
    q.push_back(quat_exp(r) * q_s);
  }
  return q;
}

std::vector<double> stamps(double duration, double dt) {
  std::vector<double> t;
  const int m = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k <= m; ++k) t.push_back(k * dt);
  return t;
}

TEST(QuaternionDmp, FixedAxisRotationEqualsTheScalarDmpOfTheAngle) {
  // Independent truth: about a fixed axis n the quaternion DMP is the scalar DMP of θ
  // (e = (θ_g − θ) n, η = τ θ̇ n), also after a goal change about the same axis.
  const double T = 1.5;
  const std::vector<double> t = stamps(T, 0.002);
  const Vec3 n = Vec3(1.0, 2.0, -0.5).normalized();
  const Quat q_s = quat_exp(Vec3(0.1, 0.2, 0.3));
  MatX theta(static_cast<Eigen::Index>(t.size()), 1);
  std::vector<Quat> q;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double u = t[k] / T;
    theta(static_cast<Eigen::Index>(k), 0) =
        1.2 * minimum_jerk_shape(u) + 0.2 * std::sin(2.0 * M_PI * u);
    q.push_back(quat_exp(theta(static_cast<Eigen::Index>(k), 0) * n) * q_s);
  }
  DmpParams p;
  QuaternionDmp qdmp(p, t, q);
  Dmp sdmp(p, t, theta);
  ASSERT_EQ(qdmp.set_goal(quat_exp(1.6 * n) * q_s), Status::ok);
  ASSERT_EQ(sdmp.set_goal((VecX(1) << 1.6).finished()), Status::ok);
  const QuaternionTrajectory rq = qdmp.rollout(0.002, 0.5);
  const DmpTrajectory rs = sdmp.rollout(0.002, 0.5);
  ASSERT_EQ(rq.size(), rs.size());
  double e = 0.0, ew = 0.0;
  for (std::size_t k = 0; k < rq.size(); ++k) {
    const Quat expect = quat_exp(rs.y(static_cast<Eigen::Index>(k), 0) * n) * q_s;
    e = std::max(e, angle_between(rq.q[k], expect));
    ew = std::max(ew, (rq.omega[k] - rs.yd(static_cast<Eigen::Index>(k), 0) * n).norm());
  }
  EXPECT_LT(e, 1e-9);
  EXPECT_LT(ew, 1e-7);
}

TEST(QuaternionDmp, ReproducesA3dOrientationPathStaysUnitAndReachesANewGoal) {
  const double T = 2.0;
  const std::vector<double> t = stamps(T, 0.002);
  const std::vector<Quat> q = orientation_demo(t, T);
  QuaternionDmp dmp(DmpParams{}, t, q);
  const QuaternionTrajectory r = dmp.rollout(0.002);
  ASSERT_EQ(r.size(), q.size());
  double e = 0.0, unit = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    e = std::max(e, angle_between(r.q[k], q[k]));
    unit = std::max(unit, std::abs(r.q[k].norm() - 1.0));
  }
  EXPECT_LT(e, 2e-3);  // rad
  EXPECT_LT(unit, 1e-12);
  // Angular velocity of the rollout against finite differences of its own quaternions.
  double ew = 0.0;
  for (std::size_t k = 1; k + 1 < r.size(); ++k) {
    const Vec3 w_fd = quat_log(r.q[k + 1] * r.q[k - 1].conjugate()) / (r.t[k + 1] - r.t[k - 1]);
    ew = std::max(ew, (w_fd - r.omega[k]).norm());
  }
  EXPECT_LT(ew, 2e-3);  // rad/s
  const Quat g = quat_exp(Vec3(0.0, 0.0, 0.7)) * dmp.goal();
  ASSERT_EQ(dmp.set_goal(g), Status::ok);
  const QuaternionTrajectory r2 = dmp.rollout(0.002, 2.0);
  EXPECT_LT(angle_between(r2.q.back(), g), 1e-4);
  EXPECT_LT(r2.omega.back().norm(), 1e-3);
}

TEST(QuaternionDmp, RejectsBadDemonstrations) {
  const std::vector<double> t = stamps(1.0, 0.01);
  std::vector<Quat> q = orientation_demo(t, 1.0);
  auto message = [&](const std::vector<Quat>& qq) -> std::string {
    try {
      QuaternionDmp dmp(DmpParams{}, t, qq);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  std::vector<Quat> bad = q;
  bad[12].coeffs() *= 1.01;
  EXPECT_NE(message(bad).find("q[12]"), std::string::npos);
  bad = q;
  bad[5].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(bad).find("sample[5]"), std::string::npos);
  bad.assign(q.begin(), q.begin() + 20);  // fewer samples than the 30 basis functions
  std::vector<double> t20(t.begin(), t.begin() + 20);
  EXPECT_THROW(QuaternionDmp(DmpParams{}, t20, bad), ConfigError);
  EXPECT_EQ(message(q), "");
}

// Pose demonstration: a reach with a bump plus the orientation path above.
std::vector<Pose> pose_demo(const std::vector<double>& t, double T) {
  const std::vector<Quat> q = orientation_demo(t, T);
  std::vector<Pose> X(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double u = t[k] / T;
    const double s = std::sin(M_PI * u);
    X[k].position = Vec3(0.5 + 0.3 * minimum_jerk_shape(u), -0.2 + 0.4 * minimum_jerk_shape(u),
                         0.3 + 0.1 * s * s);
    X[k].orientation = q[k];
  }
  return X;
}

TEST(PoseDmp, IsAPositionDmpAndAQuaternionDmpOnOneSharedPhase) {
  const double T = 2.0;
  const std::vector<double> t = stamps(T, 0.002);
  const std::vector<Pose> X = pose_demo(t, T);
  DmpParams p;
  const PoseDmp pose(p, t, X);
  MatX y(static_cast<Eigen::Index>(X.size()), 3);
  std::vector<Quat> q;
  for (std::size_t k = 0; k < X.size(); ++k) {
    y.row(static_cast<Eigen::Index>(k)) = X[k].position.transpose();
    q.push_back(X[k].orientation);
  }
  const DmpTrajectory rp = Dmp(p, t, y).rollout(0.001);
  const QuaternionTrajectory rq = QuaternionDmp(p, t, q).rollout(0.001);
  const PoseTrajectory r = pose.rollout(0.001);
  ASSERT_EQ(r.size(), rp.size());
  double ep = 0.0, eq = 0.0, e_demo = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    ep = std::max(ep,
                  (r.pose[k].position - rp.y.row(static_cast<Eigen::Index>(k)).transpose()).norm());
    eq = std::max(eq, angle_between(r.pose[k].orientation, rq.q[k]));
  }
  for (std::size_t k = 0; k < X.size(); ++k)
    e_demo = std::max(e_demo, (r.pose[2 * k].position - X[k].position).norm());
  EXPECT_LT(ep, 1e-12);
  EXPECT_LT(eq, 1e-12);
  EXPECT_LT(e_demo, 1e-3);  // m
}

TEST(PoseDmp, NewStartGoalAndDurationAndNoAllocationInTheLoop) {
  const double T = 2.0;
  const std::vector<double> t = stamps(T, 0.004);
  PoseDmp dmp(DmpParams{}, t, pose_demo(t, T));
  Pose g = dmp.goal();
  g.position += Vec3(0.05, -0.1, 0.02);
  g.orientation = (quat_exp(Vec3(0.2, 0.0, -0.1)) * g.orientation).normalized();
  Pose s = dmp.start();
  s.position += Vec3(-0.03, 0.0, 0.04);
  Pose bad = g;
  bad.position.x() = std::numeric_limits<double>::infinity();
  const Vec6 c = Vec6::Zero();
  Vec6 c_bad = Vec6::Zero();
  c_bad[4] = std::numeric_limits<double>::quiet_NaN();
  {
    MallocGuard guard;
    EXPECT_EQ(dmp.reset(s), Status::ok);
    EXPECT_EQ(dmp.set_goal(g), Status::ok);
    EXPECT_EQ(dmp.set_duration(3.0), Status::ok);
    EXPECT_EQ(dmp.set_goal(bad), Status::invalid_input);
    EXPECT_EQ(dmp.step(0.001, c_bad), Status::invalid_input);
    EXPECT_EQ(dmp.step(std::numeric_limits<double>::quiet_NaN()), Status::invalid_input);
    for (int k = 0; k < 3000; ++k) EXPECT_EQ(dmp.step(0.001, c), Status::ok);
    for (int k = 0; k < 2000; ++k) EXPECT_EQ(dmp.step(0.001), Status::ok);
    EXPECT_EQ(guard.count(), 0);
  }
  EXPECT_NEAR(dmp.time(), 5.0, 1e-9);
  EXPECT_LT((dmp.pose().position - g.position).norm(), 1e-4);
  EXPECT_LT(angle_between(dmp.pose().orientation, g.orientation), 5e-4);  // rad, at t = 5/3 τ
  EXPECT_LT(dmp.velocity().linear.norm() + dmp.velocity().angular.norm(), 1e-3);
}

}  // namespace
}  // namespace tandem::motion
