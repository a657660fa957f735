#include "tandem/safety/barrier.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/model/capsule_distance.hpp"
#include "tandem/model/data_paths.hpp"

namespace tandem::safety {
namespace {

/// A smooth point trajectory with exact derivatives: p0 + v0 t + ½ a0 t² + A sin(w t + phi).
struct Traj {
  Vec3 p0{Vec3::Zero()}, v0{Vec3::Zero()}, a0{Vec3::Zero()}, amp{Vec3::Zero()};
  double w = 0.0, phi = 0.0;
  Vec3 pos(double t) const { return p0 + v0 * t + 0.5 * a0 * t * t + amp * std::sin(w * t + phi); }
  Vec3 vel(double t) const { return v0 + a0 * t + amp * w * std::cos(w * t + phi); }
  Vec3 acc(double t) const { return a0 - amp * w * w * std::sin(w * t + phi); }
};

Vec3 rand3(std::mt19937_64& rng, double s) {
  std::uniform_real_distribution<double> u(-s, s);
  return {u(rng), u(rng), u(rng)};
}

Traj random_traj(std::mt19937_64& rng, const Vec3& p0, double speed) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Traj t;
  t.p0 = p0;
  t.v0 = rand3(rng, speed);
  t.a0 = rand3(rng, 2.0);
  t.amp = rand3(rng, 0.05);
  t.w = 1.0 + 5.0 * u(rng);
  t.phi = 6.0 * u(rng);
  return t;
}

TEST(Barrier, FunctionOfEq610) {
  const BarrierParams p;
  EXPECT_NEAR(barrier_function(p, 1.0, 0.0), std::log(2.0), 1e-15);
  // ḣ term: a_E b_E ḣ² / (1 + b_E ḣ²) = 2 * 1 * 4 / 5 at ḣ = 2.
  EXPECT_NEAR(barrier_function(p, 1.0, 2.0) - std::log(2.0), 8.0 / 5.0, 1e-15);
  EXPECT_GT(barrier_function(p, 1e-6, 0.0), 13.0);  // CBF-p2: grows without bound at h -> 0
  EXPECT_GT(barrier_function(p, 100.0, 0.0), 0.0);  // CBF-p1: non-negative on C
}

TEST(Barrier, AnalyticDerivativesMatchFiniteDifferencesAlongTrajectories) {
  // χ = [x_c, ẋ_c] with input ẍ_c, the human point moving on its own: dB/dt must equal
  // a_B ẍ_c + b_B (eq. 6.11-6.13) and dh/dt must equal ḣ.
  const BarrierParams p;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  double worst = 0.0;
  for (int n = 0; n < 600; ++n) {
    const Traj robot = random_traj(rng, Vec3::Zero(), 1.0);
    const Traj human = random_traj(rng, rand3(rng, 0.6), 1.5);
    const double radius_sum = 0.05 + 0.2 * u(rng);
    auto points = [&](double t) {
      BarrierPoints b;
      b.x_c = robot.pos(t);
      b.v_c = robot.vel(t);
      b.x_h = human.pos(t);
      b.v_h = human.vel(t);
      b.a_h = human.acc(t);
      b.radius_sum = radius_sum;
      return b;
    };
    const double t0 = 0.3, dt = 1e-5;
    const BarrierValue v0 = evaluate_barrier(p, points(t0));
    if (v0.h < 0.02) continue;  // keep away from the floor at min_h and from h <= 0
    const BarrierValue vp = evaluate_barrier(p, points(t0 + dt));
    const BarrierValue vm = evaluate_barrier(p, points(t0 - dt));
    const double dB_fd = (vp.B - vm.B) / (2 * dt);
    const double dB = v0.a_B.dot(robot.acc(t0)) + v0.b_B;
    const double tol = 1e-6 * (1.0 + std::abs(dB));
    ASSERT_NEAR(dB_fd, dB, tol) << "case " << n << " h " << v0.h << " hd " << v0.h_dot;
    ASSERT_NEAR((vp.h - vm.h) / (2 * dt), v0.h_dot, 1e-8 * (1.0 + std::abs(v0.h_dot)));
    // The row of eq. (6.11): a_B u <= γ/B - b_B is Ḃ <= γ/B.
    ASSERT_NEAR(v0.rhs, p.gamma / v0.B - v0.b_B, 1e-12 * (1.0 + std::abs(v0.rhs)));
    worst = std::max(worst, std::abs(dB_fd - dB) / (1.0 + std::abs(dB)));
    ++checked;
  }
  EXPECT_GT(checked, 300);  // most random cases were usable
  RecordProperty("worst_relative_error", std::to_string(worst));
}

// A human capsule growing at a constant rate (a lost part guarded by its grown last state):
// ḣ and Ḃ = a_B ẍ_c + b_B must still be the time derivatives of h and B, now with the radius
// sum r0 + ṙ t, against central differences.
TEST(Barrier, GrowingHumanRadiusEntersHDotAndTheRow) {
  const BarrierParams p;
  std::mt19937_64 rng(1515);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (int n = 0; n < 400; ++n) {
    const Traj robot = random_traj(rng, Vec3::Zero(), 1.0);
    const Traj human = random_traj(rng, rand3(rng, 0.8), 0.5);
    const double r0 = 0.05 + 0.1 * u(rng), rate = 1.6 * u(rng);
    auto points = [&](double t) {
      BarrierPoints b;
      b.x_c = robot.pos(t);
      b.v_c = robot.vel(t);
      b.x_h = human.pos(t);
      b.v_h = human.vel(t);
      b.a_h = human.acc(t);
      b.radius_sum = r0 + rate * t;
      b.radius_rate = rate;
      return b;
    };
    const double t0 = 0.2, dt = 1e-5;
    const BarrierValue v0 = evaluate_barrier(p, points(t0));
    if (v0.h < 0.02) continue;
    const BarrierValue vp = evaluate_barrier(p, points(t0 + dt));
    const BarrierValue vm = evaluate_barrier(p, points(t0 - dt));
    ASSERT_NEAR((vp.h - vm.h) / (2 * dt), v0.h_dot, 1e-8 * (1.0 + std::abs(v0.h_dot)));
    const double dB = v0.a_B.dot(robot.acc(t0)) + v0.b_B;
    ASSERT_NEAR((vp.B - vm.B) / (2 * dt), dB, 1e-6 * (1.0 + std::abs(dB))) << "case " << n;
    ++checked;
  }
  EXPECT_GT(checked, 150);
  // Hand-computed: robot at rest 0.5 m from a point-like human capsule growing at 1.6 m/s:
  // ḣ = -1.6 m/s although nothing moves.
  BarrierPoints still;
  still.x_c = Vec3(0.5, 0, 0);
  still.radius_sum = 0.1;
  still.radius_rate = 1.6;
  EXPECT_DOUBLE_EQ(evaluate_barrier(p, still).h_dot, -1.6);
}

TEST(Barrier, ApproachingTheHumanRestrictsAccelerationTowardsIt) {
  const BarrierParams p;
  BarrierPoints b;
  b.x_c = Vec3(0.4, 0, 0);
  b.v_c = Vec3(-0.5, 0, 0);  // 0.5 m/s towards the human point at the origin
  b.radius_sum = 0.1;
  const BarrierValue v = evaluate_barrier(p, b);
  EXPECT_NEAR(v.h, 0.4 - 0.1 - 0.1, 1e-15);
  EXPECT_NEAR(v.h_dot, -0.5, 1e-15);
  EXPECT_LT(v.a_B.dot(v.normal), 0.0);  // a_B = c nᵀ with c < 0 when approaching
  // Admissible accelerations are those along +n beyond a threshold: braking hard is allowed,
  // accelerating towards the human is not.
  EXPECT_LE(v.a_B.dot(Vec3(10.0, 0, 0)), v.rhs);   // strong braking: admissible
  EXPECT_GT(v.a_B.dot(Vec3(-10.0, 0, 0)), v.rhs);  // speeding up towards the human: not
  // At rest relative to the human the row constrains nothing (a_B = 0, b_B = 0).
  b.v_c.setZero();
  const BarrierValue r = evaluate_barrier(p, b);
  EXPECT_EQ(r.a_B.norm(), 0.0);
  EXPECT_NEAR(r.b_B, 0.0, 1e-15);
  EXPECT_GT(r.rhs, 0.0);
}

TEST(Barrier, InsideTheMarginIsFlooredAndFinite) {
  BarrierParams p;
  BarrierPoints b;
  b.x_c = Vec3(0.15, 0, 0);
  b.v_c = Vec3(-0.2, 0, 0);
  b.radius_sum = 0.1;  // h = 0.15 - 0.1 - 0.1 = -0.05
  const BarrierValue v = evaluate_barrier(p, b);
  EXPECT_TRUE(v.floored);
  EXPECT_NEAR(v.h, -0.05, 1e-15);
  EXPECT_NEAR(v.B, barrier_function(p, p.min_h, v.h_dot), 1e-12);
  EXPECT_TRUE(std::isfinite(v.rhs));
  // Coincident points: the fallback normal is used, nothing is NaN.
  b.x_c = Vec3::Zero();
  b.fallback_normal = Vec3::UnitY();
  const BarrierValue c = evaluate_barrier(p, b);
  EXPECT_EQ(c.normal, Vec3::UnitY());
  EXPECT_TRUE(std::isfinite(c.rhs));
  EXPECT_TRUE(c.a_B.allFinite());
}

TEST(Barrier, RecoveryRowInsideTheMarginIsHddotAboveTheRecoveryLaw) {
  // Inside the margin the row is ḧ >= k_r (v_r - ḣ): check row_a ẍ_c - row_rhs against
  // finite differences of ḣ along trajectories.
  const BarrierParams p;
  std::mt19937_64 rng(31);
  int checked = 0;
  for (int n = 0; n < 300; ++n) {
    const Traj robot = random_traj(rng, Vec3::Zero(), 1.0);
    const Traj human = random_traj(rng, rand3(rng, 0.15), 1.0);
    auto points = [&](double t) {
      BarrierPoints b;
      b.x_c = robot.pos(t);
      b.v_c = robot.vel(t);
      b.x_h = human.pos(t);
      b.v_h = human.vel(t);
      b.a_h = human.acc(t);
      b.radius_sum = 0.3;
      return b;
    };
    const double t0 = 0.3, dt = 1e-5;
    const BarrierValue v0 = evaluate_barrier(p, points(t0));
    if (!v0.floored || v0.rho < 0.02) continue;
    const double hdd =
        (evaluate_barrier(p, points(t0 + dt)).h_dot - evaluate_barrier(p, points(t0 - dt)).h_dot) /
        (2 * dt);
    const double row = v0.row_a.dot(robot.acc(t0)) - v0.row_rhs;  // <= 0 when admissible
    const double law = hdd - p.recovery_gain * (p.recovery_speed - v0.h_dot);
    ASSERT_NEAR(row, -law, 1e-5 * (1.0 + std::abs(law))) << "case " << n;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

// ------------------------------------------------------------------------------------------
// BarrierSet on a UR5 with a person.

class BarrierSetTest : public ::testing::Test {
 protected:
  BarrierSetTest()
      : robot_(model::load_robot(model::find_robot_file("ur5"))),
        human_(model::load_human(model::find_human_file("default"))),
        kin_(robot_),
        body_(kin_) {}

  /// The person standing 0.9 m in front of the robot, facing it, with the left forearm
  /// and hand (4 capsule ends) on the given trajectories.
  model::HumanBody person(double t, const std::array<Traj, 3>& arm) const {
    Pose X;
    X.position = Vec3(0.9, 0.0, -0.8);  // robot on a table 0.8 m high
    X.orientation = Quat(Eigen::AngleAxisd(M_PI, Vec3::UnitZ()));
    const model::SkeletonFrame s = model::standing_skeleton(human_, X, t);
    model::SkeletonMotion m;
    model::SkeletonFrame s2 = s;
    const model::SkeletonJoint joints[3] = {model::SkeletonJoint::elbow_left,
                                            model::SkeletonJoint::wrist_left,
                                            model::SkeletonJoint::hand_left};
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<std::size_t>(model::index(joints[i]));
      s2.position[u] = arm[static_cast<std::size_t>(i)].pos(t);
      m.velocity[u] = arm[static_cast<std::size_t>(i)].vel(t);
      m.acceleration[u] = arm[static_cast<std::size_t>(i)].acc(t);
    }
    model::HumanBody b;
    model::build_human_body(human_, s2, &m, b);
    return b;
  }

  std::array<Traj, 3> arm_near(const Vec3& centre, std::mt19937_64& rng) const {
    std::array<Traj, 3> a;
    a[0] = random_traj(rng, centre + Vec3(0.15, 0.1, 0.0), 0.4);
    a[1] = random_traj(rng, centre + Vec3(0.0, -0.1, 0.05), 0.4);
    a[2] = random_traj(rng, centre + Vec3(-0.05, -0.17, 0.05), 0.4);
    return a;
  }

  model::RobotDescription robot_;
  model::HumanModel human_;
  model::Kinematics kin_;
  RobotBody body_;
};

TEST_F(BarrierSetTest, NearestHumanCapsuleIsTheBruteForceMinimum) {
  std::mt19937_64 rng(8);
  for (const char* mode : {"closest", "midpoint"}) {
    BarrierSetParams p;
    p.robot_point = mode;
    BarrierSet set(p, body_.size(), 6);
    for (int trial = 0; trial < 30; ++trial) {
      JointVec q = robot_.home;
      q += JointVec(rand3(rng, 0.6).replicate<2, 1>());
      body_.update(q, JointVec::Zero(6));
      const auto arm = arm_near(Vec3(0.3, 0.2, 0.4), rng);
      const model::HumanBody h = person(0.0, arm);
      ASSERT_EQ(set.update(body_, h), Status::ok);
      ASSERT_EQ(set.rows(), body_.size());
      double min_all = 1e300;
      for (int k = 0; k < body_.size(); ++k) {
        const auto& rc = body_.capsule(k).capsule;
        double best = 1e300, best_measure = 1e300;
        int best_j = -1, best_measure_j = -1;
        for (int j = 0; j < model::kBodyParts; ++j) {
          const auto& c = h.parts[static_cast<std::size_t>(j)].capsule;
          const double d = model::capsule_distance(rc, c).distance;
          const double m =
              std::string(mode) == "closest"
                  ? d
                  : model::sphere_capsule_distance(body_.capsule(k).midpoint, rc.radius, c);
          if (d < best) best = d, best_j = j;
          if (m < best_measure) best_measure = m, best_measure_j = j;
        }
        min_all = std::min(min_all, best);
        EXPECT_NEAR(set.clearance(k), best, 1e-12);
        EXPECT_EQ(set.nearest_part(k), best_j);
        const BarrierRow& row = set.row(k);
        EXPECT_EQ(row.body, k);
        EXPECT_EQ(row.human_part, best_measure_j) << mode;
        // h is the chosen measure minus D_s: the consistent h of thesis-notes.
        EXPECT_NEAR(row.value.h, best_measure - p.barrier.safety_distance, 1e-12) << mode;
        if (std::string(mode) == "midpoint") {
          EXPECT_LT((row.points.x_c - body_.capsule(k).midpoint).norm(), 1e-15);
        }
      }
      EXPECT_NEAR(set.min_clearance(), min_all, 1e-12);
    }
  }
}

// D_s per part (a hand-over): each link's row goes to the part of smallest h = clearance − D_s
// of that part, h uses it, and a part without a row still counts in the clearances.
TEST_F(BarrierSetTest, PerPartSafetyDistancesChooseAndShapeTheRows) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 0.2);
  BarrierSetParams p;
  BarrierSet set(p, body_.size(), 6);
  const int hand = static_cast<int>(model::BodyPart::hand_left);
  int rows_on_a_changed_part = 0;
  for (int trial = 0; trial < 30; ++trial) {
    std::array<double, model::kBodyParts> d{};
    for (auto& x : d) x = u(rng);
    d[static_cast<std::size_t>(hand)] = trial % 2 ? BarrierSet::kNoRow : 0.0;
    set.set_part_safety_distances(d);
    JointVec q = robot_.home;
    q += JointVec(rand3(rng, 0.6).replicate<2, 1>());
    body_.update(q, JointVec::Zero(6));
    const model::HumanBody h = person(0.0, arm_near(Vec3(0.3, 0.2, 0.4), rng));
    ASSERT_EQ(set.update(body_, h), Status::ok);
    for (int k = 0; k < body_.size(); ++k) {
      double best_h = 1e300, best_d = 1e300;
      int best_j = -1;
      for (int j = 0; j < model::kBodyParts; ++j) {
        const double dist = model::capsule_distance(body_.capsule(k).capsule, h.parts[static_cast<std::size_t>(j)].capsule).distance;
        best_d = std::min(best_d, dist);
        if (trial % 2 && j == hand) continue;  // no row for the hand
        if (dist - d[static_cast<std::size_t>(j)] < best_h) best_h = dist - d[static_cast<std::size_t>(j)], best_j = j;
      }
      const BarrierRow& row = set.row(k);
      EXPECT_EQ(row.human_part, best_j) << trial << " " << k;
      EXPECT_NEAR(row.value.h, best_h, 1e-12);
      EXPECT_NEAR(set.clearance(k), best_d, 1e-12);  // the hand included, row or not
      rows_on_a_changed_part += d[static_cast<std::size_t>(best_j)] != p.barrier.safety_distance;
    }
  }
  EXPECT_GT(rows_on_a_changed_part, 0);
  // Back to the default: every part at BarrierParams::safety_distance; bad values are "no row".
  set.reset_part_safety_distances();
  for (int j = 0; j < model::kBodyParts; ++j) EXPECT_EQ(set.part_safety_distance(j), p.barrier.safety_distance);
  std::array<double, model::kBodyParts> bad{};
  bad.fill(std::numeric_limits<double>::quiet_NaN());
  set.set_part_safety_distances(bad);
  EXPECT_EQ(set.part_safety_distance(0), BarrierSet::kNoRow);
}

TEST_F(BarrierSetTest, RowDerivativesMatchFiniteDifferencesAlongJointAndHumanTrajectories) {
  // Robot on q(t) = q0 + qd0 t + ½ qdd t², the forearm and hand moving: for the material
  // points of each row (x_c fixed on its link, x_h at its parameter on the human capsule),
  // dB/dt = S q̈ + a_B J̇_p q̇ + b_B (eq. 6.14-6.16) — every Jacobian and bias term enters.
  std::mt19937_64 rng(77);
  int checked = 0;
  for (const char* mode : {"closest", "midpoint"}) {
    BarrierSetParams p;
    p.robot_point = mode;
    p.capsules_per_link = 2;
    p.credit_human_retreat = true;  // the estimate as it is: B follows the human's motion exactly
    BarrierSet set(p, body_.size(), 6);
    for (int trial = 0; trial < 25; ++trial) {
      JointVec q0 = robot_.home;
      q0 += JointVec(rand3(rng, 0.5).replicate<2, 1>());
      const JointVec qd0 = JointVec(rand3(rng, 0.8).replicate<2, 1>());
      const JointVec qdd = JointVec(rand3(rng, 2.0).replicate<2, 1>());
      auto q_at = [&](double t) -> JointVec { return q0 + qd0 * t + 0.5 * qdd * t * t; };
      auto qd_at = [&](double t) -> JointVec { return qd0 + qdd * t; };
      const auto arm = arm_near(Vec3(0.25, 0.25, 0.45), rng);
      const double t0 = 0.2, dt = 1e-5;
      body_.update(q_at(t0), qd_at(t0));
      ASSERT_EQ(set.update(body_, person(t0, arm)), Status::ok);
      for (int r = 0; r < set.rows(); ++r) {
        const BarrierRow& row = set.row(r);
        if (row.value.h < 0.02) continue;
        body_.update(q_at(t0), qd_at(t0));  // B_at of the previous row moved it
        const Vec3 p_local = body_.link_pose(row.link).inverse() * row.points.x_c;
        const auto part = static_cast<model::BodyPart>(row.human_part);
        auto B_at = [&](double t) {
          body_.update(q_at(t), qd_at(t));
          const model::HumanBody h = person(t, arm);
          BarrierPoints pts;
          pts.x_c = body_.link_pose(row.link) * p_local;
          pts.v_c = body_.point_velocity(row.link, pts.x_c);
          pts.x_h = h.part(part).point(row.t_human);
          pts.v_h = h.part(part).velocity(row.t_human);
          pts.a_h = h.part(part).acceleration(row.t_human);
          pts.radius_sum = row.points.radius_sum;
          return evaluate_barrier(p.barrier, pts).B;
        };
        const double fd = (B_at(t0 + dt) - B_at(t0 - dt)) / (2 * dt);

        const double analytic = row.S.dot(qdd) + row.value.a_B.dot(row.bias) + row.value.b_B;
        ASSERT_NEAR(fd, analytic, 1e-6 * (1.0 + std::abs(analytic)))
            << mode << " row " << r << " link " << row.link << " part " << row.human_part;
        // And the row is exactly Ḃ <= γ/B written in q̈.
        ASSERT_NEAR(row.bound - row.S.dot(qdd), p.barrier.gamma / row.value.B - analytic,
                    1e-9 * (1.0 + std::abs(analytic)));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST_F(BarrierSetTest, ClearanceRateIsTheRowsHDot) {
  // The true clearance (closest pair re-selected at every time) has derivative ḣ of the row
  // (the closest pair's sliding is second order): finite differences of min distance.
  std::mt19937_64 rng(5);
  BarrierSetParams credit;
  credit.credit_human_retreat = true;  // ḣ of the human's motion as it is, retreats included
  BarrierSet set(credit, body_.size(), 6);
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const JointVec q0 = robot_.home + JointVec(rand3(rng, 0.4).replicate<2, 1>());
    const JointVec qd0 = JointVec(rand3(rng, 0.8).replicate<2, 1>());
    const auto arm = arm_near(Vec3(0.25, 0.25, 0.45), rng);
    auto clearance_at = [&](double t, int k) {
      body_.update(q0 + qd0 * t, qd0);
      set.update(body_, person(t, arm));
      return set.clearance(k);
    };
    const double dt = 1e-6;
    for (int k = 0; k < body_.size(); ++k) {
      body_.update(q0, qd0);
      set.update(body_, person(0.0, arm));
      const BarrierRow row = set.row(k);
      if (row.value.h < 0.0) continue;
      const double fd = (clearance_at(dt, k) - clearance_at(-dt, k)) / (2 * dt);
      ASSERT_NEAR(fd, row.value.h_dot, 1e-5) << "capsule " << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

TEST_F(BarrierSetTest, AnEstimatedRetreatGivesTheRowOfAStillArmAnApproachCountsInFull) {
  // The left forearm and hand translate along one row's normal n (from the human point to the
  // robot point) at speed s with acceleration a: away from the robot (-n) or towards it (+n).
  // By default a retreat is not credited: the row is the one of the same arm held still; the
  // approach counts in full (ḣ lower by s). With credit_human_retreat the retreat raises ḣ by s.
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BarrierSetParams p;  // credit_human_retreat = false
  BarrierSetParams credit = p;
  credit.credit_human_retreat = true;
  BarrierSet set(p, body_.size(), 6), still_set(p, body_.size(), 6),
      credit_set(credit, body_.size(), 6);
  const auto forearm = model::index(model::BodyPart::forearm_left);
  const auto hand = model::index(model::BodyPart::hand_left);
  auto find_row = [](const BarrierSet& bs, int body, int part) -> const BarrierRow* {
    for (int r = 0; r < bs.rows(); ++r)
      if (bs.row(r).body == body && bs.row(r).human_part == part) return &bs.row(r);
    return nullptr;
  };
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const JointVec q = robot_.home + JointVec(rand3(rng, 0.4).replicate<2, 1>());
    const JointVec qd = JointVec(rand3(rng, 0.6).replicate<2, 1>());  // the robot moves too
    body_.update(q, qd);
    std::array<Traj, 3> still = arm_near(Vec3(0.25, 0.25, 0.45), rng);
    for (auto& j : still) j = Traj{j.pos(0.0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0, 0.0};
    ASSERT_EQ(still_set.update(body_, person(0.0, still)), Status::ok);
    const BarrierRow* row = nullptr;  // the nearest forearm or hand row, not inside the margin
    for (int r = 0; r < still_set.rows(); ++r) {
      const BarrierRow& c = still_set.row(r);
      if ((c.human_part == forearm || c.human_part == hand) && c.value.h > 0.02 &&
          (row == nullptr || c.value.h < row->value.h))
        row = &c;
    }
    if (row == nullptr) continue;
    const Vec3 n = row->value.normal;
    const double speed = 0.2 + 0.6 * u(rng), accel = 0.5 + 2.5 * u(rng);
    auto moving = [&](double sign) {
      std::array<Traj, 3> a = still;
      for (auto& j : a) j.v0 = sign * speed * n, j.a0 = sign * accel * n;
      return a;
    };
    ASSERT_EQ(set.update(body_, person(0.0, moving(-1.0))), Status::ok);
    ASSERT_EQ(credit_set.update(body_, person(0.0, moving(-1.0))), Status::ok);
    const BarrierRow* away = find_row(set, row->body, row->human_part);
    const BarrierRow* away_credited = find_row(credit_set, row->body, row->human_part);
    ASSERT_TRUE(away != nullptr && away_credited != nullptr);
    EXPECT_NEAR(away->value.h_dot, row->value.h_dot, 1e-12);
    EXPECT_NEAR(away->bound, row->bound, 1e-9 * (1.0 + std::abs(row->bound)));
    EXPECT_NEAR(away_credited->value.h_dot, row->value.h_dot + speed, 1e-9);

    ASSERT_EQ(set.update(body_, person(0.0, moving(+1.0))), Status::ok);
    ASSERT_EQ(credit_set.update(body_, person(0.0, moving(+1.0))), Status::ok);
    const BarrierRow* towards = find_row(set, row->body, row->human_part);
    const BarrierRow* towards_credited = find_row(credit_set, row->body, row->human_part);
    ASSERT_TRUE(towards != nullptr && towards_credited != nullptr);
    EXPECT_NEAR(towards->value.h_dot, row->value.h_dot - speed, 1e-9);
    EXPECT_EQ(towards->bound, towards_credited->bound);
    ++checked;
  }
  EXPECT_GT(checked, 15);
}

TEST_F(BarrierSetTest, SelectionOptionsAndBadHumans) {
  std::mt19937_64 rng(1);
  body_.update(robot_.home, JointVec::Zero(6));
  const model::HumanBody h = person(0.0, arm_near(Vec3(0.3, 0.2, 0.4), rng));
  BarrierSetParams p;
  p.first_link = 1;
  p.capsules_per_link = 3;
  p.upper_body_only = true;
  BarrierSet set(p, body_.size(), 6);
  ASSERT_EQ(set.update(body_, h), Status::ok);
  int expected = 0;
  for (int k = 0; k < body_.size(); ++k) expected += body_.capsule(k).link >= 1 ? 3 : 0;
  EXPECT_EQ(set.rows(), expected);
  for (int r = 0; r < set.rows(); ++r) {
    EXPECT_GE(set.row(r).link, 1);
    EXPECT_TRUE(model::is_upper_body(static_cast<model::BodyPart>(set.row(r).human_part)));
  }
  // Three distinct parts per capsule, in increasing clearance.
  EXPECT_NE(set.row(0).human_part, set.row(1).human_part);
  EXPECT_LE(set.row(0).clearance, set.row(1).clearance);
  EXPECT_LE(set.row(1).clearance, set.row(2).clearance);

  // rows = false (the baselines): the same clearances, no row.
  BarrierSetParams off = p;
  off.rows = false;
  BarrierSet distances_only(off, body_.size(), 6);
  ASSERT_EQ(distances_only.update(body_, h), Status::ok);
  EXPECT_EQ(distances_only.rows(), 0);
  EXPECT_EQ(distances_only.min_clearance(), set.min_clearance());
  EXPECT_TRUE(std::isfinite(distances_only.min_clearance()));

  model::HumanBody none = h;
  for (auto& c : none.parts) c.usable = false;
  EXPECT_EQ(set.update(body_, none), Status::invalid_input);
  EXPECT_EQ(set.rows(), 0);
  EXPECT_TRUE(std::isinf(set.min_clearance()));
  model::HumanBody bad = h;
  bad.parts[2].capsule.a.x() = kNaN;
  EXPECT_EQ(set.update(body_, bad), Status::invalid_input);
  EXPECT_EQ(set.rows(), 0);
  BarrierSetParams wrong;
  wrong.robot_point = "centre";
  EXPECT_THROW(BarrierSet(wrong, 6, 6), ConfigError);
  wrong = {};
  wrong.barrier.gamma = -1.0;
  EXPECT_THROW(BarrierSet(wrong, 6, 6), ConfigError);
}

TEST_F(BarrierSetTest, UpdateDoesNotAllocate) {
  std::mt19937_64 rng(3);
  BarrierSetParams p;
  p.capsules_per_link = 2;
  BarrierSet set(p, body_.size(), 6);
  const model::HumanBody h = person(0.0, arm_near(Vec3(0.3, 0.2, 0.4), rng));
  const JointVec qd = JointVec::Constant(6, 0.2);
  MallocGuard g;
  body_.update(robot_.home, qd);
  const Status s = set.update(body_, h);
  EXPECT_EQ(g.count(), 0);
  EXPECT_EQ(s, Status::ok);
}

}  // namespace
}  // namespace tandem::safety
