#include "tandem/safety/safety_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/model/capsule_distance.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/safety/cartesian_pd.hpp"

namespace tandem::safety {
namespace {

using model::SkeletonJoint;

/// A "person" of whom only the left forearm and hand are tracked (the other joints invalid,
/// so only those two capsules are usable), on scripted straight-line motions.
struct ArmScript {
  Vec3 elbow, wrist, hand;      // at t = 0
  Vec3 velocity{Vec3::Zero()};  // common velocity until t_stop
  double t_stop = 0.0;
  model::HumanBody body(const model::HumanModel& m, double t) const {
    const double tt = std::min(t, t_stop);
    const Vec3 shift = velocity * tt;
    const Vec3 v = t < t_stop ? velocity : Vec3(Vec3::Zero());
    model::SkeletonFrame s;
    s.stamp = t;
    model::SkeletonMotion mo;
    const std::pair<SkeletonJoint, Vec3> joints[3] = {{SkeletonJoint::elbow_left, elbow},
                                                      {SkeletonJoint::wrist_left, wrist},
                                                      {SkeletonJoint::hand_left, hand}};
    for (const auto& [j, p] : joints) {
      const auto u = static_cast<std::size_t>(model::index(j));
      s.position[u] = p + shift;
      s.valid[u] = true;
      mo.velocity[u] = v;
    }
    model::HumanBody b;
    model::build_human_body(m, s, &mo, b);
    return b;
  }
};

class SafetyFilterTest : public ::testing::Test {
 protected:
  SafetyFilterTest()
      : robot_(model::load_robot(model::find_robot_file("ur5"))),
        human_(model::load_human(model::find_human_file("default"))),
        kin_(robot_) {}

  /// Smallest surface distance robot-human, computed independently (Kinematics + capsules).
  double clearance(const JointVec& q, const model::HumanBody& h) const {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kin_.dof(); ++i) {
      const auto& c = robot_.joints[static_cast<std::size_t>(i)].capsule;
      if (!c) continue;
      const Pose X = kin_.fk_link(q, i);
      const model::Capsule rc{X * c->a, X * c->b, c->radius};
      for (const auto& part : h.parts)
        if (part.usable) best = std::min(best, model::capsule_distance(rc, part.capsule).distance);
    }
    return best;
  }

  /// The person far away (all 12 capsules usable, 3 m behind the robot).
  model::HumanBody far_person() const {
    Pose X;
    X.position = Vec3(3.0, 0.0, -0.8);
    model::HumanBody b;
    model::build_human_body(human_, model::standing_skeleton(human_, X), nullptr, b);
    return b;
  }

  model::RobotDescription robot_;
  model::HumanModel human_;
  model::Kinematics kin_;
};

TEST_F(SafetyFilterTest, DefaultsAreTable61AndTheRobotLimitsBind) {
  const SafetyFilterParams p;
  EXPECT_EQ(p.barriers.barrier.gamma, 30.0);
  EXPECT_EQ(p.barriers.barrier.a_e, 2.0);
  EXPECT_EQ(p.barriers.barrier.b_e, 1.0);
  EXPECT_EQ(p.barriers.barrier.safety_distance, 0.10);
  EXPECT_EQ(p.max_joint_acceleration, 1.4);
  EXPECT_EQ(p.max_joint_velocity, 8.0);
  EXPECT_EQ(p.fallback_scale, 0.8);
  SafetyFilter f(p, kin_);
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(f.acceleration_bounds()[j], 1.4);        // UR5 limit 15 rad/s² (estimate)
    EXPECT_NEAR(f.velocity_bounds()[j], M_PI, 1e-12);  // UR5: 180 deg/s < 8 rad/s
  }
  SafetyFilterParams bad;
  bad.task_rows = 4;
  EXPECT_THROW(SafetyFilter(bad, kin_), ConfigError);
  bad = {};
  bad.fallback_scale = 1.0;
  EXPECT_THROW(SafetyFilter(bad, kin_), ConfigError);
  bad = {};
  bad.barriers.robot_point = "tip";
  EXPECT_THROW(SafetyFilter(bad, kin_), ConfigError);
}

TEST_F(SafetyFilterTest, FarFromTheHumanTheNominalMotionPassesUnchanged) {
  // Minimally invasive: with the person 3 m away no barrier is active, and q̈ is the
  // unconstrained minimiser of the objective, computed here from KDL's J and J̇q̇ with LDLT.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const model::HumanBody person = far_person();
  for (int task_rows : {3, 6}) {
    SafetyFilterParams p;
    p.task_rows = task_rows;
    SafetyFilter f(p, kin_);
    for (int trial = 0; trial < 20; ++trial) {
      JointVec q = robot_.home, qd(6);
      for (int j = 0; j < 6; ++j) {
        q[j] += 0.3 * u(rng);
        qd[j] = 0.2 * u(rng);
      }
      SafetyFilterInput in;
      in.q = q;
      in.qd = qd;
      for (int r = 0; r < 6; ++r) in.xdd_des[r] = 0.05 * u(rng);
      in.human = &person;
      SafetyFilterOutput out;
      ASSERT_EQ(f.update(in, out), Status::ok);
      EXPECT_EQ(out.mode, SafetyMode::nominal);
      EXPECT_EQ(out.active_barriers, 0);
      EXPECT_EQ(out.active_bounds, 0);  // small accelerations: no bound active either
      Jacobian6 J;
      Vec6 jdqd;
      kin_.jacobian(q, J);
      kin_.jacobian_dot_qdot(q, qd, jdqd);
      Vec6 w = Vec6::Ones();
      w.tail<3>().setConstant(p.orientation_weight * p.orientation_weight);
      const Eigen::MatrixXd Jt = J.topRows(task_rows);
      const Eigen::VectorXd e = (in.xdd_des - jdqd).head(task_rows);
      const Eigen::MatrixXd W = w.head(task_rows).asDiagonal();
      const Eigen::MatrixXd H =
          Jt.transpose() * W * Jt + p.regularization * Eigen::MatrixXd::Identity(6, 6);
      // q̈₀ = −k_null (I − J⁺J) q̇ with the exact pseudo-inverse.
      const Eigen::MatrixXd pinv = Jt.completeOrthogonalDecomposition().pseudoInverse();
      const Eigen::VectorXd qdd0 =
          -p.null_space_damping * (Eigen::MatrixXd::Identity(6, 6) - pinv * Jt) * qd;
      const Eigen::VectorXd rhs = Jt.transpose() * W * e + p.regularization * qdd0;
      const Eigen::VectorXd qdd = H.ldlt().solve(rhs);
      EXPECT_LT((out.qdd - qdd).norm(), 1e-9 * (1.0 + qdd.norm()));
      // The regularisation costs little of the task: within 1 % of ‖ẍ_des − J̇q̇‖.
      EXPECT_LT((Jt * out.qdd - e).norm(), 0.01 * e.norm() + 1e-6);
      EXPECT_NEAR(out.task_deviation, (W.cwiseSqrt() * (Jt * out.qdd - e)).norm(), 1e-12);
      // Command integration.
      EXPECT_LT((out.qd_cmd - (qd + out.qdd * p.period)).norm(), 1e-15);
      EXPECT_LT((out.q_cmd - (q + qd * p.period + 0.5 * out.qdd * p.period * p.period)).norm(),
                1e-15);
      EXPECT_GT(out.min_clearance, 1.5);
    }
  }
}

TEST_F(SafetyFilterTest, ConstrainedSolutionsKeepEveryBarrierAndBound) {
  // A forearm coming down onto the robot's forearm (0.15 m/s), the robot nominally holding
  // its pose, closed loop: at every cycle check Ḃ ≤ γ/B for every row with KDL's point
  // Jacobian and J̇q̇ (not the filter's), and the acceleration and velocity bounds.
  SafetyFilterParams p;
  p.barriers.capsules_per_link = 2;
  p.barriers.barrier.gamma = 5.0;
  SafetyFilter f(p, kin_);
  const CartesianPd pd(CartesianPdParams{});
  ArmScript arm;
  arm.elbow = Vec3(-0.2, 0.184, 0.964);
  arm.wrist = Vec3(-0.2, -0.066, 0.964);
  arm.hand = Vec3(-0.2, -0.146, 0.964);
  arm.velocity = Vec3(0.0, 0.0, -0.15);
  arm.t_stop = 2.5;
  const Pose tip0 = kin_.fk(robot_.home);
  JointVec q = robot_.home, qd = JointVec::Zero(6);
  int constrained = 0, checked_rows = 0, infeasible = 0;
  for (int k = 0; k < 2500; ++k) {
    const model::HumanBody h = arm.body(human_, k * p.period);
    CartesianReference ref;
    ref.pose = tip0;
    Jacobian6 J;
    kin_.jacobian(q, J);
    SafetyFilterInput in;
    in.q = q;
    in.qd = qd;
    pd.update(ref, kin_.fk(q), J * qd, in.xdd_des);
    in.human = &h;
    SafetyFilterOutput out;
    const Status s = f.update(in, out);
    if (!usable(s)) {  // fallback cycles: nothing to check
      ASSERT_EQ(s, Status::infeasible);
      ++infeasible;
      q = out.q_cmd;
      qd = out.qd_cmd;
      continue;
    }
    constrained += out.active_barriers > 0 ? 1 : 0;
    const BarrierSet& set = f.barriers();
    ASSERT_EQ(out.rows, set.rows());
    for (int r = 0; r < set.rows(); ++r) {
      const BarrierRow& row = set.row(r);
      if (row.value.floored) continue;  // recovery rows: a different law
      const Pose X = kin_.fk_link(q, row.link);
      const Vec3 p_local = X.inverse() * row.points.x_c;
      Jacobian3 Jp;
      Vec3 bias;
      kin_.point_jacobian(q, row.link, p_local, Jp);
      kin_.point_bias_acceleration(q, qd, row.link, p_local, bias);
      const double B_dot = row.value.a_B.dot(Jp * out.qdd + bias) + row.value.b_B;
      ASSERT_LE(B_dot, p.barriers.barrier.gamma / row.value.B + 1e-6 * (1 + std::abs(B_dot)))
          << "cycle " << k << " row " << r;
      ++checked_rows;
    }
    for (int j = 0; j < 6; ++j) {
      ASSERT_LE(std::abs(out.qdd[j]), f.acceleration_bounds()[j] + 1e-9);
      ASSERT_LE(std::abs(out.qd_cmd[j]), f.velocity_bounds()[j] + 1e-9);
    }
    q = out.q_cmd;
    qd = out.qd_cmd;
  }
  EXPECT_GT(constrained, 500);  // the scenario does exercise the barriers
  EXPECT_GT(checked_rows, 10000);
  // With gamma = 5 the QP stays feasible here (measured 0 of 2500 cycles; the same pressing arm
  // in ClosedLoopKeeps... has no fallback cycle either): every cycle is checked above.
  EXPECT_EQ(infeasible, 0);
}

/// Closed loop at 1 kHz on a kinematic UR5 (q, q̇ ← the command), nominal from the PD of
/// eq. (6.21) on a Cartesian reference. Returns the smallest clearance − D_s seen, with the
/// number of fallback cycles.
struct LoopResult {
  double min_h = 1e9;
  int fallback_cycles = 0;
  int constrained_cycles = 0;
  double final_tip_error = 0.0;
};

/// Closed loop at 1 kHz on a kinematic UR5 (q, q̇ ← the command), nominal from the PD of
/// eq. (6.21) on a Cartesian reference: a straight line from the start to `goal` at 0.15 m/s,
/// then hold. `filtered` false runs the same QP with the person 10 m away (the nominal motion).
LoopResult closed_loop(
    const model::RobotDescription& robot, const model::HumanModel& human,
    const model::Kinematics& kin, const SafetyFilterParams& p, bool filtered, const ArmScript& arm,
    const Vec3& goal, double duration,
    const std::function<double(const JointVec&, const model::HumanBody&)>& clearance) {
  SafetyFilter f(p, kin);
  const CartesianPd pd(CartesianPdParams{});
  JointVec q = robot.home, qd = JointVec::Zero(6);
  f.reset(q);
  const Pose tip0 = kin.fk(q);
  Pose far;
  far.position = Vec3(10, 0, 0);
  model::HumanBody nobody;
  model::build_human_body(human, model::standing_skeleton(human, far), nullptr, nobody);
  LoopResult res;
  const int steps = static_cast<int>(duration / p.period);
  const double len = (goal - tip0.position).norm();
  for (int k = 0; k < steps; ++k) {
    const double t = k * p.period;
    const model::HumanBody h = arm.body(human, t);
    res.min_h = std::min(res.min_h, clearance(q, h) - p.barriers.barrier.safety_distance);
    CartesianReference ref;
    ref.pose = tip0;
    if (len > 0.0) {
      const double s = std::min(1.0, 0.15 * t / len);
      ref.pose.position = tip0.position + s * (goal - tip0.position);
      if (s < 1.0) ref.twist.head<3>() = 0.15 * (goal - tip0.position) / len;
    }
    Jacobian6 J;
    kin.jacobian(q, J);
    SafetyFilterInput in;
    in.q = q;
    in.qd = qd;
    pd.update(ref, kin.fk(q), J * qd, in.xdd_des);
    in.human = filtered ? &h : &nobody;
    SafetyFilterOutput out;
    f.update(in, out);
    EXPECT_TRUE(out.q_cmd.allFinite());
    res.fallback_cycles += out.mode == SafetyMode::fallback ? 1 : 0;
    res.constrained_cycles += out.mode == SafetyMode::constrained ? 1 : 0;
    q = out.q_cmd;
    qd = out.qd_cmd;
  }
  res.final_tip_error = (kin.fk(q).position - goal).norm();
  return res;
}

TEST_F(SafetyFilterTest, ClosedLoopKeepsTheMarginWhileTheNominalMotionWouldCollide) {
  const double Ds = 0.10;
  const Pose tip0 = kin_.fk(robot_.home);
  auto clr = [this](const JointVec& q, const model::HumanBody& h) { return clearance(q, h); };
  auto run = [&](const SafetyFilterParams& p, bool filtered, const ArmScript& arm, const Vec3& goal,
                 double duration) {
    return closed_loop(robot_, human_, kin_, p, filtered, arm, goal, duration, clr);
  };
  const SafetyFilterParams defaults;  // table 6.1: γ = 30
  SafetyFilterParams early = defaults;
  early.barriers.barrier.gamma = 5.0;  // reacts earlier (docs/safety-barriers.md)
  auto forearm_at = [](const Vec3& c) {
    ArmScript a;
    a.elbow = c + Vec3(0.2, 0, 0);
    a.wrist = c + Vec3(-0.05, 0, 0);
    a.hand = c + Vec3(-0.13, 0, 0);
    return a;
  };
  const Vec3 goal = tip0.position + Vec3(0.0, 0.7, 0.1);

  // 1. The tip moves (0.15 m/s) towards a forearm held still across its way.
  const ArmScript still = forearm_at(tip0.position + Vec3(0.0, 0.5, 0.1));
  ASSERT_GT(clearance(robot_.home, still.body(human_, 0.0)) - Ds, 0.15);  // starts well clear
  const LoopResult still_nominal = run(defaults, false, still, goal, 5.5);
  const LoopResult still_safe = run(defaults, true, still, goal, 5.5);
  const LoopResult still_early = run(early, true, still, goal, 5.5);
  EXPECT_LT(still_nominal.min_h, -0.05);  // unfiltered, the robot would run through the arm
  // Acceptance: h >= -1 cm. Measured (deterministic): gamma 30 -0.33 mm (it lets the arm come
  // to D_s), gamma 5 +5.5 mm; the limits hold those to 2 mm and to D_s itself.
  EXPECT_GE(still_safe.min_h, -0.002);
  EXPECT_GE(still_early.min_h, 0.0);
  EXPECT_GT(still_safe.constrained_cycles, 100);

  // 2. The forearm moves into the robot's way at 0.1 m/s while the robot comes, and stays.
  ArmScript coming = forearm_at(tip0.position + Vec3(0.0, 0.9, 0.1));
  coming.velocity = Vec3(0.0, -0.1, 0.0);
  coming.t_stop = 4.0;  // ends at y + 0.5, in the robot's way
  const LoopResult coming_nominal = run(defaults, false, coming, goal, 5.5);
  const LoopResult coming_early = run(early, true, coming, goal, 5.5);
  EXPECT_LT(coming_nominal.min_h, -0.05);
  EXPECT_GE(coming_early.min_h, 0.0);  // acceptance -1 cm; measured +1.0 mm

  // 3. The robot holds its pose; a forearm comes down onto its forearm link at 0.15 m/s and
  //    stays there (4 cm into the robot's capsule): the robot must give way at the person's
  //    speed.
  ArmScript falling;
  falling.elbow = Vec3(-0.2, -0.016 + 0.2, 0.964);
  falling.wrist = Vec3(-0.2, -0.016 - 0.05, 0.964);
  falling.hand = Vec3(-0.2, -0.016 - 0.13, 0.964);
  falling.velocity = Vec3(0, 0, -0.15);
  falling.t_stop = (0.45 - 0.065) / 0.15;  // axis 0.065 m above the robot's: capsules overlap
  ASSERT_GT(clearance(robot_.home, falling.body(human_, 0.0)) - Ds, 0.15);
  const LoopResult hold_nominal = run(defaults, false, falling, tip0.position, 4.0);
  const LoopResult hold_early = run(early, true, falling, tip0.position, 4.0);
  EXPECT_LT(hold_nominal.min_h, -0.1);
  EXPECT_GE(hold_early.min_h, 0.0);  // acceptance -1 cm; measured +9.0 mm
  EXPECT_EQ(hold_early.fallback_cycles, 0);

  // With γ = 30 (table 6.1) the barrier lets a person who moves towards the robot come to
  // about a centimetre before it asks for more than α = 1.4 rad/s² allows: the QP becomes
  // infeasible, the fallback stops the robot, and the person goes on into the margin (the
  // thesis's behaviour, a documented limit of the default tuning).
  const LoopResult coming_safe = run(defaults, true, coming, goal, 5.5);
  const LoopResult hold_safe = run(defaults, true, falling, tip0.position, 4.0);
  EXPECT_GT(hold_safe.fallback_cycles, 0);
  EXPECT_GT(coming_safe.fallback_cycles, 0);

  std::printf(
      "closed loop, min h [m] / fallback cycles: still: gamma 30 %.4f/%d, gamma 5 "
      "%.4f/%d, unfiltered %.3f | coming 0.1 m/s: gamma 30 %.4f/%d, gamma 5 %.4f/%d, "
      "unfiltered %.3f | pressing 0.15 m/s: gamma 30 %.4f/%d, gamma 5 %.4f/%d, "
      "unfiltered %.3f\n",
      still_safe.min_h, still_safe.fallback_cycles, still_early.min_h, still_early.fallback_cycles,
      still_nominal.min_h, coming_safe.min_h, coming_safe.fallback_cycles, coming_early.min_h,
      coming_early.fallback_cycles, coming_nominal.min_h, hold_safe.min_h,
      hold_safe.fallback_cycles, hold_early.min_h, hold_early.fallback_cycles, hold_nominal.min_h);
}

TEST_F(SafetyFilterTest, InfeasibleGivesTheScaledVelocityFallbackThenResumes) {
  SafetyFilterParams p;
  SafetyFilter f(p, kin_);
  f.reset(robot_.home);
  // Build up a commanded velocity with the person far away.
  const model::HumanBody far = far_person();
  SafetyFilterInput in;
  in.q = robot_.home;
  in.qd = JointVec::Zero(6);
  in.xdd_des << 0.3, 0.0, 0.0, 0, 0, 0;
  in.human = &far;
  SafetyFilterOutput out;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(f.update(in, out), Status::ok);
    in.q = out.q_cmd;
    in.qd = out.qd_cmd;
  }
  const JointVec v0 = out.qd_cmd;
  ASSERT_GT(v0.norm(), 0.05);
  // A forearm 2 cm outside the margin of the robot's forearm, coming at 2 m/s: no admissible
  // acceleration within α = 1.4 rad/s² (the row asks for hundreds of m/s²).
  ArmScript fast;
  const Pose Xf = kin_.fk_link(in.q, 2);
  const Vec3 mid = Xf * robot_.joints[2].capsule->midpoint();
  const Vec3 top = mid + Vec3(0, 0, 0.055 + 0.05 + 0.10 + 0.02);
  fast.elbow = top + Vec3(0, 0.2, 0);
  fast.wrist = top + Vec3(0, -0.05, 0);
  fast.hand = top + Vec3(0, -0.13, 0);
  fast.velocity = Vec3(0, 0, -2.0);
  fast.t_stop = 1.0;
  const model::HumanBody h = fast.body(human_, 0.0);
  in.human = &h;
  const double factor = std::pow(0.8, p.period / p.fallback_period);
  JointVec last = v0;
  for (int k = 1; k <= 50; ++k) {
    ASSERT_EQ(f.update(in, out), Status::infeasible);
    EXPECT_EQ(out.mode, SafetyMode::fallback);
    EXPECT_EQ(out.consecutive_infeasible, k);
    // 20 % per 0.04 s: the last commanded velocity times 0.8^(Δt / 0.04 s).
    EXPECT_LT((out.qd_cmd - factor * last).norm(), 1e-12);
    EXPECT_LT((out.q_cmd - (in.q + 0.5 * (in.qd + out.qd_cmd) * p.period)).norm(), 1e-14);
    last = out.qd_cmd;
    in.q = out.q_cmd;
    in.qd = out.qd_cmd;
  }
  // At the thesis's 25 Hz the factor is exactly 0.8 per cycle.
  SafetyFilterParams slow = p;
  slow.period = 0.04;
  SafetyFilter f25(slow, kin_);
  SafetyFilterInput in25 = in;
  f25.reset(in.q);
  SafetyFilterOutput o25;
  in25.human = &far;
  in25.qd = JointVec::Zero(6);
  for (int k = 0; k < 5; ++k) {
    f25.update(in25, o25);
    in25.q = o25.q_cmd;
    in25.qd = o25.qd_cmd;
  }
  const JointVec v25 = o25.qd_cmd;
  ASSERT_GT(v25.norm(), 0.01);
  const Pose X25 = kin_.fk_link(in25.q, 2);
  const Vec3 top25 = X25 * robot_.joints[2].capsule->midpoint() + Vec3(0, 0, 0.225);
  ArmScript fast25 = fast;
  fast25.elbow = top25 + Vec3(0, 0.2, 0);
  fast25.wrist = top25 + Vec3(0, -0.05, 0);
  fast25.hand = top25 + Vec3(0, -0.13, 0);
  const model::HumanBody h25 = fast25.body(human_, 0.0);
  in25.human = &h25;
  ASSERT_EQ(f25.update(in25, o25), Status::infeasible);
  EXPECT_LT((o25.qd_cmd - 0.8 * v25).norm(), 1e-12);
  // Repeated infeasibility ends at rest.
  for (int k = 0; k < 2000; ++k) {
    f.update(in, out);
    in.q = out.q_cmd;
    in.qd = out.qd_cmd;
  }
  EXPECT_EQ(out.qd_cmd.norm(), 0.0);
  // The person leaves: feasible again, the filter resumes the nominal motion.
  in.human = &far;
  ASSERT_EQ(f.update(in, out), Status::ok);
  EXPECT_EQ(out.mode, SafetyMode::nominal);
  EXPECT_EQ(out.consecutive_infeasible, 0);
  EXPECT_GT(out.qdd.norm(), 0.0);
}

// relaxation_weight > 0: on the same infeasible cycle the filter takes the least-violating
// motion within the joint bounds instead of braking: the robot's forearm accelerates away from
// the arm coming down (ḧ of the pair larger than under the velocity-scaling fallback), the
// bounds hold, and the cycle is still reported infeasible. No allocation.
TEST_F(SafetyFilterTest, RelaxedFallbackMovesAwayWithinTheBounds) {
  SafetyFilterParams p;
  p.relaxation_weight = 100.0;
  SafetyFilter relaxed(p, kin_);
  SafetyFilter plain(SafetyFilterParams{}, kin_);
  const model::HumanBody far = far_person();
  SafetyFilterInput in;
  in.q = robot_.home;
  in.qd = JointVec::Zero(6);
  in.xdd_des << 0.3, 0.0, 0.0, 0, 0, 0;
  in.human = &far;
  SafetyFilterOutput out;
  relaxed.reset(robot_.home);
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(relaxed.update(in, out), Status::ok);
    in.q = out.q_cmd;
    in.qd = out.qd_cmd;
  }
  plain.reset(in.q);
  ArmScript fast;
  const Pose Xf = kin_.fk_link(in.q, 2);
  const Vec3 top =
      Xf * robot_.joints[2].capsule->midpoint() + Vec3(0, 0, 0.055 + 0.05 + 0.10 + 0.02);
  fast.elbow = top + Vec3(0, 0.2, 0);
  fast.wrist = top + Vec3(0, -0.05, 0);
  fast.hand = top + Vec3(0, -0.13, 0);
  fast.velocity = Vec3(0, 0, -2.0);
  fast.t_stop = 1.0;
  const model::HumanBody h = fast.body(human_, 0.0);
  in.human = &h;
  SafetyFilterOutput o_plain;
  ASSERT_EQ(plain.update(in, o_plain), Status::infeasible);
  Status st = Status::ok;
  {
    MallocGuard guard;
    st = relaxed.update(in, out);
    EXPECT_EQ(guard.count(), 0);
  }
  ASSERT_EQ(st, Status::infeasible);
  EXPECT_EQ(out.mode, SafetyMode::fallback);
  ASSERT_TRUE(out.qdd.allFinite());
  const JointVec& alpha = relaxed.acceleration_bounds();
  for (int j = 0; j < 6; ++j) EXPECT_LE(std::abs(out.qdd[j]), alpha[j] + 1e-9) << j;
  // The forearm midpoint's upward acceleration: away from the arm above it.
  Jacobian3 Jp;
  const Vec3 mid_local = robot_.joints[2].capsule->midpoint();
  kin_.point_jacobian(in.q, 2, mid_local, Jp);
  const double up_relaxed = (Jp * out.qdd).z(), up_plain = (Jp * o_plain.qdd).z();
  EXPECT_GT(up_relaxed, up_plain + 0.1);
}

TEST_F(SafetyFilterTest, UnknownHumanOrBadInputStopsAlongThePath) {
  SafetyFilterParams p;
  SafetyFilter f(p, kin_);
  const model::HumanBody far = far_person();
  SafetyFilterInput in;
  in.q = robot_.home;
  in.qd = JointVec::Zero(6);
  in.qd << 0.5, -0.3, 0.2, 0.1, 0.0, -0.4;
  in.xdd_des << 0.3, 0.0, 0.0, 0, 0, 0;
  in.human = &far;
  in.human_known = false;  // the caller says: stale or lost
  SafetyFilterOutput out;
  ASSERT_EQ(f.update(in, out), Status::invalid_input);
  EXPECT_EQ(out.mode, SafetyMode::stopping);
  // Along the path: q̇_cmd parallel to q̇, the fastest joint at the stop deceleration.
  const double a = p.stop_deceleration;
  const double scale = 1.0 - p.period * a / 0.5;
  EXPECT_LT((out.qd_cmd - scale * in.qd).norm(), 1e-12);
  // It reaches rest in |q̇|max / a = 0.1 s.
  int k = 1;
  while (out.qd_cmd.norm() > 0.0 && k < 1000) {
    in.q = out.q_cmd;
    in.qd = out.qd_cmd;
    f.update(in, out);
    ++k;
  }
  EXPECT_NEAR(k * p.period, 0.5 / a, 2 * p.period);

  // No usable capsule, or a NaN in a usable one: unknown as well.
  model::HumanBody none = far;
  for (auto& c : none.parts) c.usable = false;
  in.human_known = true;
  in.human = &none;
  in.qd = JointVec::Constant(6, 0.2);
  EXPECT_EQ(f.update(in, out), Status::invalid_input);
  model::HumanBody nan = far;
  nan.parts[1].velocity_a.x() = kNaN;
  in.human = &nan;
  EXPECT_EQ(f.update(in, out), Status::invalid_input);
  EXPECT_TRUE(out.q_cmd.allFinite());
  in.human = nullptr;
  EXPECT_EQ(f.update(in, out), Status::invalid_input);
  // NaN robot state: stop from the last command; the output stays finite.
  in.human = &far;
  const JointVec last_q = out.q_cmd, last_qd = out.qd_cmd;
  in.q[2] = kNaN;
  EXPECT_EQ(f.update(in, out), Status::invalid_input);
  EXPECT_TRUE(out.q_cmd.allFinite());
  EXPECT_TRUE(out.qd_cmd.allFinite());
  EXPECT_LT((out.q_cmd - (last_q + 0.5 * (last_qd + out.qd_cmd) * p.period)).norm(), 1e-14);
  in.q = robot_.home;
  in.xdd_des[1] = kNaN;
  EXPECT_EQ(f.update(in, out), Status::invalid_input);
  EXPECT_TRUE(out.qdd.allFinite());
  in.qd.resize(5);
  in.xdd_des.setZero();
  EXPECT_EQ(f.update(in, out), Status::invalid_input);
  EXPECT_TRUE(out.q_cmd.allFinite());
}

// Taking over a moving robot (e.g. at the end of hand guiding): reset(q, q̇). A NaN state in the
// first period then brakes along the path from that q̇, at the stop deceleration; after reset(q)
// the same period commands rest at once (the velocity step a moving arm must not get).
TEST_F(SafetyFilterTest, ResetFromAMovingStateBrakesFromItsVelocity) {
  SafetyFilterParams p;
  JointVec qd(6);
  qd << 0.5, -0.3, 0.2, 0.1, 0.0, -0.4;
  const model::HumanBody far = far_person();
  SafetyFilterInput bad;
  bad.q = robot_.home;
  bad.q[1] = kNaN;
  bad.qd = qd;
  bad.human = &far;
  SafetyFilterOutput out;

  SafetyFilter moving(p, kin_);
  moving.reset(robot_.home, qd);
  ASSERT_EQ(moving.update(bad, out), Status::invalid_input);
  const double scale = 1.0 - p.period * p.stop_deceleration / 0.5;
  EXPECT_LT((out.qd_cmd - scale * qd).norm(), 1e-12);
  EXPECT_LT((out.q_cmd - (robot_.home + 0.5 * (qd + out.qd_cmd) * p.period)).norm(), 1e-14);

  SafetyFilter rest(p, kin_);
  rest.reset(robot_.home);
  ASSERT_EQ(rest.update(bad, out), Status::invalid_input);
  EXPECT_EQ(out.qd_cmd.norm(), 0.0);
  EXPECT_EQ(out.q_cmd, robot_.home);

  JointVec wrong = qd;
  wrong[3] = kNaN;
  EXPECT_THROW(moving.reset(robot_.home, wrong), ConfigError);
  EXPECT_THROW(moving.reset(robot_.home, JointVec::Zero(5)), ConfigError);
}

// A joint turning fast towards its limit (wrist 1 at 3 rad/s, 0.3 rad from the UR5's 2π): the
// filter brakes it within its range, and only because of the range (the same robot without it
// runs past the limit; the simulated arm would stop there, its command state would not).
TEST_F(SafetyFilterTest, AJointTurningTowardsItsLimitBrakesWithinItsRange) {
  SafetyFilterParams p;
  p.max_joint_acceleration = 15.0;
  const model::HumanBody far = far_person();
  const double upper = robot_.joints[3].limits.upper;
  ASSERT_GT(upper, 6.0);
  auto run = [&](const model::Kinematics& kin) {
    SafetyFilter f(p, kin);
    JointVec q = robot_.home, qd = JointVec::Zero(6);
    q[3] = upper - 0.3;
    qd[3] = 3.0;
    f.reset(q, qd);
    double q_max = q[3];
    SafetyFilterInput in;
    in.human = &far;
    SafetyFilterOutput out;
    for (int i = 0; i < 500; ++i) {
      in.q = q;
      in.qd = qd;
      f.update(in, out);
      q = out.q_cmd;
      qd = out.qd_cmd;
      q_max = std::max(q_max, q[3]);
    }
    return q_max;
  };
  const double with_range = run(kin_);
  EXPECT_LE(with_range, upper);
  EXPECT_GT(with_range, upper - 0.05);  // it brakes late enough to use the range
  model::RobotDescription free = robot_;
  free.joints[3].limits.lower = free.joints[3].limits.upper = 0.0;
  const model::Kinematics kin_free(free);
  EXPECT_GT(run(kin_free), upper + 0.05);
}

TEST_F(SafetyFilterTest, UpdateDoesNotAllocateInAnyMode) {
  SafetyFilterParams p;
  p.task_rows = 6;
  SafetyFilter f(p, kin_);
  ArmScript arm;
  const Vec3 top(-0.2, -0.016, 0.514 + 0.35);
  arm.elbow = top + Vec3(0, 0.2, 0);
  arm.wrist = top + Vec3(0, -0.05, 0);
  arm.hand = top + Vec3(0, -0.13, 0);
  arm.velocity = Vec3(0, 0, -0.2);
  arm.t_stop = 1.0;
  const model::HumanBody near = arm.body(human_, 0.0);
  arm.velocity = Vec3(0, 0, -2.0);
  arm.elbow.z() = arm.wrist.z() = arm.hand.z() = 0.514 + 0.23;
  const model::HumanBody fast = arm.body(human_, 0.0);
  SafetyFilterInput in;
  in.q = robot_.home;
  in.qd = JointVec::Constant(6, 0.1);
  in.xdd_des << 0, 0, 0.5, 0, 0, 0;
  in.human = &near;
  SafetyFilterOutput out;
  Status s1, s2, s3;
  {
    MallocGuard g;
    s1 = f.update(in, out);
    in.human = &fast;
    s2 = f.update(in, out);
    in.human_known = false;
    s3 = f.update(in, out);
    EXPECT_EQ(g.count(), 0);
  }
  EXPECT_TRUE(usable(s1)) << to_string(s1);
  EXPECT_EQ(s2, Status::infeasible);
  EXPECT_EQ(s3, Status::invalid_input);
}

}  // namespace
}  // namespace tandem::safety
