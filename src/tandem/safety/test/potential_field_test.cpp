#include "tandem/safety/potential_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/model/capsule_distance.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/safety/cartesian_pd.hpp"

namespace tandem::safety {
namespace {

using model::SkeletonJoint;

class PotentialFieldTest : public ::testing::Test {
 protected:
  PotentialFieldTest()
      : robot_(model::load_robot(model::find_robot_file("ur5"))),
        human_(model::load_human(model::find_human_file("default"))),
        kin_(robot_) {}

  /// Only the left forearm tracked, along x at `c`.
  model::HumanBody forearm(const Vec3& c) const {
    model::SkeletonFrame s;
    const std::pair<SkeletonJoint, Vec3> j[2] = {{SkeletonJoint::elbow_left, c + Vec3(0.15, 0, 0)},
                                                 {SkeletonJoint::wrist_left, c - Vec3(0.1, 0, 0)}};
    for (const auto& [joint, p] : j) {
      const auto u = static_cast<std::size_t>(model::index(joint));
      s.position[u] = p;
      s.valid[u] = true;
    }
    model::HumanBody b;
    model::build_human_body(human_, s, nullptr, b);
    return b;
  }

  model::RobotDescription robot_;
  model::HumanModel human_;
  model::Kinematics kin_;
};

TEST_F(PotentialFieldTest, RepulsionIsKhatibsFirasGradient) {
  const PotentialFieldParams p;
  const PotentialField f(p, kin_);
  // η (1/d − 1/ρ₀) / d² with d = clearance − D_s.
  const double d = 0.05;
  EXPECT_NEAR(f.repulsion(0.1 + d, 0.0), p.gain * (1 / d - 1 / 0.3) / (d * d), 1e-12);
  // It is −dU/dd of U = ½ η (1/d − 1/ρ₀)² (central difference).
  auto U = [&](double x) { return 0.5 * p.gain * std::pow(1 / x - 1 / 0.3, 2); };
  EXPECT_NEAR(f.repulsion(0.1 + d, 0.0), -(U(d + 1e-7) - U(d - 1e-7)) / 2e-7, 1e-5);
  EXPECT_EQ(f.repulsion(0.1 + 0.31, 0.0), 0.0);   // beyond the influence distance
  EXPECT_EQ(f.repulsion(0.1 + 0.31, -1.0), 0.0);  // no damping outside either
  EXPECT_NEAR(f.repulsion(0.1 + d, -0.2) - f.repulsion(0.1 + d, 0.0), 5.0 * 0.2, 1e-12);
  EXPECT_EQ(f.repulsion(0.1 + d, 0.3), f.repulsion(0.1 + d, 0.0));  // moving apart: no damping
  const double dm = p.min_distance;                                 // floored inside the margin
  EXPECT_NEAR(f.repulsion(0.0, 0.0), p.gain * (1 / dm - 1 / 0.3) / (dm * dm), 1e-9);
}

TEST_F(PotentialFieldTest, FarAwayItIsTheSafetyFiltersNominalMotion) {
  PotentialField pf(PotentialFieldParams{}, kin_);
  SafetyFilter sf(SafetyFilterParams{}, kin_);
  const model::HumanBody far = forearm(Vec3(3, 0, 0));
  SafetyFilterInput in;
  in.q = robot_.home;
  in.qd = JointVec::Constant(6, 0.1);
  in.xdd_des << 0.05, -0.02, 0.03, 0, 0, 0;
  in.human = &far;
  PotentialFieldOutput po;
  SafetyFilterOutput so;
  EXPECT_EQ(pf.update(in, po), Status::ok);
  EXPECT_EQ(sf.update(in, so), Status::ok);
  EXPECT_LT((po.qdd - so.qdd).norm(), 1e-8 * (1 + so.qdd.norm()));
  EXPECT_EQ(po.capsules_in_field, 0);
}

TEST_F(PotentialFieldTest, FieldIsMappedByThePointJacobianTranspose) {
  PotentialFieldParams p;
  p.max_joint_acceleration = 1e3;  // no clamping here
  PotentialField pf(p, kin_);
  // A forearm 6 cm beyond the margin above the robot's forearm link.
  const model::HumanBody h = forearm(Vec3(-0.2, -0.016, 0.514 + 0.055 + 0.05 + 0.1 + 0.06));
  SafetyFilterInput in;
  in.q = robot_.home;
  in.qd = JointVec::Zero(6);
  in.human = &h;
  PotentialFieldOutput out;
  EXPECT_EQ(pf.update(in, out), Status::limited);
  EXPECT_GT(out.capsules_in_field, 0);
  // Independent: the field at every robot capsule through KDL's point Jacobian.
  JointVec expected = JointVec::Zero(6);
  for (int i = 0; i < 6; ++i) {
    const auto& c = robot_.joints[static_cast<std::size_t>(i)].capsule;
    const Pose X = kin_.fk_link(in.q, i);
    const model::Capsule rc{X * c->a, X * c->b, c->radius};
    const model::CapsuleDistance cd =
        model::capsule_distance(rc, h.part(model::BodyPart::forearm_left).capsule);
    const double a = pf.repulsion(cd.distance, 0.0);
    if (a == 0.0) continue;
    Jacobian3 Jp;
    kin_.point_jacobian(in.q, i, X.inverse() * cd.point_1, Jp);
    expected += Jp.transpose() * (a * cd.normal);
  }
  EXPECT_GT(expected.norm(), 0.1);
  EXPECT_LT((out.qdd - out.qdd_nominal - expected).norm(), 1e-9 * (1 + expected.norm()));
  // The push moves the robot's forearm down, away from the arm above it: ż of its midpoint < 0.
  Jacobian3 J2;
  kin_.point_jacobian(in.q, 2, kin_.link_midpoint_local(2), J2);
  EXPECT_LT((J2 * out.qdd).z(), 0.0);
}

TEST_F(PotentialFieldTest, ClampedByTheBoundsAndReducesPenetrationInClosedLoop) {
  PotentialFieldParams p;
  PotentialField pf(p, kin_);
  const CartesianPd pd(CartesianPdParams{});
  const Pose tip0 = kin_.fk(robot_.home);
  // The tip moves at 0.15 m/s towards a forearm across its way (the safety filter's case 1).
  const Vec3 c = tip0.position + Vec3(0.0, 0.5, 0.1);
  model::SkeletonFrame s;
  const std::pair<SkeletonJoint, Vec3> j[3] = {{SkeletonJoint::elbow_left, c + Vec3(0.2, 0, 0)},
                                               {SkeletonJoint::wrist_left, c + Vec3(-0.05, 0, 0)},
                                               {SkeletonJoint::hand_left, c + Vec3(-0.13, 0, 0)}};
  for (const auto& [joint, pos] : j) {
    const auto u = static_cast<std::size_t>(model::index(joint));
    s.position[u] = pos;
    s.valid[u] = true;
  }
  model::HumanBody h;
  model::build_human_body(human_, s, nullptr, h);
  const Vec3 goal = tip0.position + Vec3(0.0, 0.7, 0.1);
  auto min_h = [&](bool field) {
    JointVec q = robot_.home, qd = JointVec::Zero(6);
    pf.reset(q);
    double mh = 1e9;
    const model::HumanBody far = forearm(Vec3(10, 0, 0));
    for (int k = 0; k < 5500; ++k) {
      const double t = k * p.period;
      const double sp = std::min(1.0, 0.15 * t / 0.707);
      CartesianReference ref;
      ref.pose = tip0;
      ref.pose.position = tip0.position + sp * (goal - tip0.position);
      if (sp < 1.0) ref.twist.head<3>() = 0.15 * (goal - tip0.position) / 0.707;
      Jacobian6 J;
      kin_.jacobian(q, J);
      SafetyFilterInput in;
      in.q = q;
      in.qd = qd;
      pd.update(ref, kin_.fk(q), J * qd, in.xdd_des);
      in.human = field ? &h : &far;
      PotentialFieldOutput out;
      pf.update(in, out);
      for (int i = 0; i < 6; ++i) {
        EXPECT_LE(std::abs(out.qdd[i]), 1.4 + 1e-12);
        EXPECT_LE(std::abs(out.qd_cmd[i]), M_PI + 1e-12);
      }
      double clr = 1e9;
      for (int i = 0; i < 6; ++i) {
        const auto& cap = robot_.joints[static_cast<std::size_t>(i)].capsule;
        const Pose X = kin_.fk_link(q, i);
        for (const auto& part : h.parts)
          if (part.usable)
            clr = std::min(
                clr, model::capsule_distance({X * cap->a, X * cap->b, cap->radius}, part.capsule)
                         .distance);
      }
      mh = std::min(mh, clr - p.safety_distance);
      q = out.q_cmd;
      qd = out.qd_cmd;
    }
    return mh;
  };
  const double nominal = min_h(false), with_field = min_h(true);
  EXPECT_LT(nominal, -0.05);
  // Measured +37.1 mm (nominal -205 mm): the field keeps the whole safety distance here.
  EXPECT_GT(with_field, 0.0);
  std::printf("potential field, static arm: min h %.4f m (nominal %.4f m)\n", with_field, nominal);
}

TEST_F(PotentialFieldTest, UnknownHumanStopsAndNothingAllocates) {
  PotentialField pf(PotentialFieldParams{}, kin_);
  const model::HumanBody h = forearm(Vec3(-0.2, -0.016, 0.9));
  SafetyFilterInput in;
  in.q = robot_.home;
  in.qd = JointVec::Constant(6, 0.2);
  in.human = &h;
  in.human_known = false;
  PotentialFieldOutput out;
  EXPECT_EQ(pf.update(in, out), Status::invalid_input);
  EXPECT_LT((out.qd_cmd - (1.0 - 1e-3 * 5.0 / 0.2) * in.qd).norm(), 1e-12);
  in.human_known = true;
  in.q[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pf.update(in, out), Status::invalid_input);
  EXPECT_TRUE(out.q_cmd.allFinite());
  in.q = robot_.home;
  MallocGuard g;
  const Status s = pf.update(in, out);
  EXPECT_EQ(g.count(), 0);
  EXPECT_TRUE(usable(s));
}

}  // namespace
}  // namespace tandem::safety
