#include "tandem/safety/lost_part_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/model/capsule_distance.hpp"
#include "tandem/model/data_paths.hpp"

namespace tandem::safety {
namespace {

using model::BodyPart;
using model::SkeletonJoint;

class LostPartGuardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    human = model::load_human(model::find_human_file("default"));
    frame = model::standing_skeleton(human, Pose{Vec3(0.9, 0.1, -0.8), Quat::Identity()});
  }
  /// The body at time t with every joint measured `age` s ago, optionally the right hand lost,
  /// every joint fused at velocity v (its positions those of the standing skeleton + offset).
  model::HumanBody body(double t, double age, bool hand_lost, const Vec3& v = Vec3::Zero(),
                        const Vec3& offset = Vec3::Zero()) {
    model::SkeletonFrame f = frame;
    f.stamp = t;
    for (auto& x : f.position) x += offset;
    model::SkeletonMotion m;
    m.age.fill(age);
    m.velocity.fill(v);
    if (hand_lost) {
      f.valid[static_cast<std::size_t>(model::index(SkeletonJoint::hand_right))] = false;
      m.age[static_cast<std::size_t>(model::index(SkeletonJoint::hand_right))] = kInf;
    }
    model::HumanBody b;
    model::build_human_body(human, f, &m, b);
    return b;
  }
  model::HumanModel human;
  model::SkeletonFrame frame;
};

/// The guard before it carried lost parts on: the speed ball only (these tests hand-compute it).
LostPartParams speed_only() {
  LostPartParams p;
  p.extrapolate = false;
  return p;
}

/// The carried-on guard (off by default) with the default bounds.
LostPartParams carried_on() {
  LostPartParams p;
  p.extrapolate = true;
  return p;
}

const model::BodyCapsule& part_of(const model::HumanBody& b, BodyPart p) { return b.part(p); }

TEST_F(LostPartGuardTest, FreshPartsPassThroughUnchanged) {
  LostPartGuard g;
  model::HumanBody out;
  const model::HumanBody in = body(1.0, 0.02, false);
  EXPECT_EQ(g.update(in, 1.0, out), Status::ok);
  EXPECT_EQ(g.guarded_parts(), 0);
  for (int i = 0; i < model::kBodyParts; ++i) {
    const auto& a = in.parts[static_cast<std::size_t>(i)];
    const auto& b = out.parts[static_cast<std::size_t>(i)];
    EXPECT_TRUE(b.usable);
    EXPECT_FALSE(b.guarded);
    EXPECT_EQ(b.capsule.radius, a.capsule.radius);
    EXPECT_EQ(b.capsule.a, a.capsule.a);
    EXPECT_EQ(b.radius_rate, 0.0);
  }
}

// Hand-computed: the hand part (wrist - hand) was last measured at 1.0 - 0.02 = 0.98 s. At
// 1.25 s its joint is lost: the capsule is the anchor grown by 1.6 m/s x 0.27 s = 0.432 m.
TEST_F(LostPartGuardTest, LostHandIsItsLastCapsuleGrownBySpeedTimesAge) {
  LostPartGuard g(speed_only());
  model::HumanBody out;
  const model::HumanBody fresh = body(1.0, 0.02, false);
  ASSERT_EQ(g.update(fresh, 1.0, out), Status::ok);
  EXPECT_EQ(g.update(body(1.25, 0.02, true), 1.25, out), Status::limited);
  EXPECT_EQ(g.guarded_parts(), 1);
  const auto& h = part_of(out, BodyPart::hand_right);
  const auto& h0 = part_of(fresh, BodyPart::hand_right);
  EXPECT_TRUE(h.usable);
  EXPECT_TRUE(h.guarded);
  EXPECT_NEAR(h.capsule.radius, h0.capsule.radius + 0.432, 1e-12);
  EXPECT_NEAR(g.max_growth(), 0.432, 1e-12);
  EXPECT_EQ(h.capsule.a, h0.capsule.a);
  EXPECT_EQ(h.capsule.b, h0.capsule.b);
  EXPECT_EQ(h.radius_rate, 1.6);
  EXPECT_EQ(h.velocity_a, Vec3::Zero());
  EXPECT_NEAR(h.age, 0.27, 1e-12);
  // The other parts are tracked as before.
  EXPECT_FALSE(part_of(out, BodyPart::forearm_right).guarded);
  EXPECT_EQ(part_of(out, BodyPart::forearm_right).capsule.radius,
            part_of(fresh, BodyPart::forearm_right).capsule.radius);
}

// Valid but old data (the fusion extrapolates up to its joint timeout) is guarded too: with
// every joint 0.15 s old at t = 2 s (anchors from t = 1.9 s, measured at 1.9 - 0.02 s), each
// part is its anchor grown by 1.6 x 0.12 = 0.192 m.
TEST_F(LostPartGuardTest, StaleDataIsGuardedFromTheLastFreshState) {
  LostPartGuard g(speed_only());
  model::HumanBody out;
  ASSERT_EQ(g.update(body(1.9, 0.02, false), 1.9, out), Status::ok);
  EXPECT_EQ(g.update(body(2.0, 0.15, false), 2.0, out), Status::limited);
  EXPECT_EQ(g.guarded_parts(), model::kBodyParts);
  EXPECT_NEAR(part_of(out, BodyPart::torso).capsule.radius,
              human.part_radius(BodyPart::torso) + 0.192, 1e-12);
  // At exactly stale_age the data counts as fresh again; stale (not lost) parts kept their
  // filters, so they are tracked as before at once, with no settling.
  EXPECT_EQ(g.update(body(2.1, 0.1, false), 2.1, out), Status::ok);
  EXPECT_EQ(part_of(out, BodyPart::torso).capsule.radius, human.part_radius(BodyPart::torso));
  EXPECT_EQ(part_of(out, BodyPart::torso).radius_rate, 0.0);
}

// 3.5 m of growth takes 2.1875 s at 1.6 m/s: at 2.17 s of age the person is known, at 2.2 s not.
TEST_F(LostPartGuardTest, GrowthBeyondTheLimitMakesThePersonUnknownUntilSeenAgain) {
  LostPartGuard g(speed_only());
  model::HumanBody out;
  ASSERT_EQ(g.update(body(1.0, 0.0, false), 1.0, out), Status::ok);
  EXPECT_EQ(g.update(body(3.17, 0.0, true), 3.17, out), Status::limited);
  EXPECT_EQ(g.update(body(3.2, 0.0, true), 3.2, out), Status::fault);
  EXPECT_NEAR(g.max_growth(), 1.6 * 2.2, 1e-12);
  EXPECT_EQ(g.update(body(4.0, 0.0, true), 4.0, out), Status::fault);  // still lost
  // Seen again: the person is known, the hand where it is seen (grown by 1.6 x 0.01 s) but
  // settling for 0.2 s (its restarted velocity not trusted: static, approaching at 1.6 m/s).
  const model::HumanBody back = body(4.1, 0.01, false);
  EXPECT_EQ(g.update(back, 4.1, out), Status::limited);
  const auto& h = part_of(out, BodyPart::hand_right);
  EXPECT_TRUE(h.guarded);
  EXPECT_EQ(h.capsule.a, part_of(back, BodyPart::hand_right).capsule.a);
  EXPECT_NEAR(h.capsule.radius, human.part_radius(BodyPart::hand_right) + 0.016, 1e-12);
  EXPECT_EQ(h.radius_rate, 1.6);
  EXPECT_EQ(g.guarded_parts(), 1);
  EXPECT_EQ(g.update(body(4.29, 0.01, false), 4.29, out), Status::limited);
  EXPECT_EQ(g.update(body(4.31, 0.01, false), 4.31, out), Status::ok);
  EXPECT_FALSE(part_of(out, BodyPart::hand_right).guarded);
  // A smaller limit and speed, as parameters.
  LostPartParams p = speed_only();
  p.max_human_speed = 1.0;
  p.max_growth = 0.2;
  LostPartGuard small(p);
  ASSERT_EQ(small.update(body(1.0, 0.0, false), 1.0, out), Status::ok);
  EXPECT_EQ(small.update(body(1.19, 0.0, true), 1.19, out), Status::limited);
  EXPECT_NEAR(part_of(out, BodyPart::hand_right).capsule.radius,
              human.part_radius(BodyPart::hand_right) + 0.19, 1e-12);
  EXPECT_EQ(small.update(body(1.21, 0.0, true), 1.21, out), Status::fault);
}

TEST_F(LostPartGuardTest, APartNeverSeenFreshStaysUnusableAndDisabledDropsLostParts) {
  LostPartGuard g;
  model::HumanBody out;
  EXPECT_EQ(g.update(body(1.0, 0.0, true), 1.0, out), Status::limited);
  EXPECT_FALSE(part_of(out, BodyPart::hand_right).usable);
  EXPECT_EQ(g.guarded_parts(), 0);
  LostPartParams off;
  off.enabled = false;
  LostPartGuard old(off);
  ASSERT_EQ(old.update(body(1.0, 0.0, false), 1.0, out), Status::ok);
  EXPECT_EQ(old.update(body(1.3, 0.0, true), 1.3, out), Status::limited);
  EXPECT_FALSE(part_of(out, BodyPart::hand_right).usable);  // dropped: the defect of issue 15
  // Bad input.
  EXPECT_EQ(g.update(body(1.0, 0.0, false), kNaN, out), Status::invalid_input);
  LostPartParams bad;
  bad.max_human_speed = -1.0;
  EXPECT_THROW(LostPartGuard{bad}, ConfigError);
}

// The guarded capsule is conservative: a hand moving at most v_max from its last measured
// state, in any seeded random way, is never nearer a robot capsule than the guarded capsule is
// (each end point within v_max x age of its anchor). The margin of the check is 1e-12 m.
TEST_F(LostPartGuardTest, GuardedCapsuleIsNeverFartherThanAHandMovingAtMostVmax) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  auto unit = [&] {
    Vec3 v(u(rng), u(rng), u(rng));
    return Vec3(v.normalized());
  };
  int checked = 0, closer = 0;
  for (int n = 0; n < 2000; ++n) {
    LostPartGuard g(speed_only());
    model::HumanBody out;
    const double t0 = 1.0, age0 = 0.05 * u01(rng);
    ASSERT_EQ(g.update(body(t0, age0, false), t0, out), Status::ok);
    const model::BodyCapsule anchor = part_of(body(t0, age0, false), BodyPart::hand_right);
    // Truth: each end point moved from its value at the last measurement (t0 - age0, taken
    // equal to the anchor) along a two-leg path at speeds <= v_max.
    const double t = t0 + 0.45 * u01(rng);
    const double T = t - (t0 - age0);
    auto moved = [&](const Vec3& p) {
      const double s = u01(rng), f = 1.6 * u01(rng);
      return Vec3(p + f * (s * T) * unit() + f * ((1 - s) * T) * unit());
    };
    model::Capsule truth = anchor.capsule;
    truth.a = moved(anchor.capsule.a);
    truth.b = moved(anchor.capsule.b);
    if (g.update(body(t, 0.0, true), t, out) != Status::limited) continue;
    const model::BodyCapsule& guarded = part_of(out, BodyPart::hand_right);
    ASSERT_TRUE(guarded.guarded);
    model::Capsule robot{Vec3(0.5 * u(rng), 0.5 * u(rng), 0.3 * u(rng)), Vec3::Zero(), 0.05};
    robot.b = robot.a + 0.3 * unit();
    const double d_truth = model::capsule_distance(robot, truth).distance;
    const double d_guard = model::capsule_distance(robot, guarded.capsule).distance;
    ASSERT_LE(d_guard, d_truth + 1e-12) << "case " << n;
    closer += d_guard < d_truth - 0.01 ? 1 : 0;
    ++checked;
  }
  EXPECT_GT(checked, 1900);
  EXPECT_GT(closer, checked / 2);  // and not vacuously: usually clearly more conservative
}

// Hand-computed lenses: two unit balls 1 m apart meet on a circle of radius √3/2 half-way; a
// ball inside the other is the answer; a lens holding a great circle of a ball is that ball.
// Random points of both balls are inside the answer, and the answer moves continuously.
TEST(ClosestBallOfLens, HoldsTheIntersectionOfTheTwoBalls) {
  const Vec3 o = Vec3::Zero(), x = Vec3::UnitX();
  Ball b = closest_ball_of_lens(o, 1.0, x, 1.0);
  EXPECT_NEAR(b.radius, std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_NEAR((b.centre - 0.5 * x).norm(), 0.0, 1e-12);
  b = closest_ball_of_lens(o, 1.0, 0.2 * x, 0.3);  // the small one inside
  EXPECT_EQ(b.radius, 0.3);
  EXPECT_EQ(b.centre, 0.2 * x);
  b = closest_ball_of_lens(o, 1.0, 0.5 * x, 1.2);  // plane at x < 0: the first ball
  EXPECT_EQ(b.radius, 1.0);
  EXPECT_EQ(b.centre, o);
  b = closest_ball_of_lens(o, 0.0, o, 0.0);
  EXPECT_EQ(b.radius, 0.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  int inside = 0;
  for (int n = 0; n < 300; ++n) {
    const double r1 = 0.05 + u01(rng), r2 = 0.05 + u01(rng);
    const Vec3 c1(u(rng), u(rng), u(rng));
    const Vec3 c2 = c1 + (r1 + r2) * u01(rng) * Vec3(u(rng), u(rng), u(rng)).normalized();
    const Ball lens = closest_ball_of_lens(c1, r1, c2, r2);
    EXPECT_LE(lens.radius, std::min(r1, r2) + 1e-12);
    for (int k = 0; k < 200; ++k) {
      const Vec3 p = c1 + r1 * Vec3(u(rng), u(rng), u(rng));
      if ((p - c1).norm() > r1 || (p - c2).norm() > r2) continue;
      ASSERT_LE((p - lens.centre).norm(), lens.radius + 1e-12) << n;
      ++inside;
    }
    // Continuity: a 1 µm move of the second centre moves the answer by about as much (worst
    // over these 300 lenses 4.0e-6 m: the lens's corner amplifies it; 2e-5 leaves 5x).
    const Ball moved = closest_ball_of_lens(c1, r1, c2 + 1e-6 * Vec3::UnitY(), r2);
    EXPECT_LT((moved.centre - lens.centre).norm() + std::abs(moved.radius - lens.radius), 2e-5)
        << n;
  }
  EXPECT_GT(inside, 10000);  // points that tested the hull (13 380 with this seed)
}

// Issue 15, the hand lost mid-reach: a hand that goes on moving within the bounds (speed <= v_max,
// acceleration <= a_max, its fused velocity at the anchor within e_v of the true one) is inside
// the carried-on guard, seeded random motions over 0-0.6 s of loss; the guard's growth is never
// larger than the speed ball's, and in the first 0.1 s of loss it is at most 80 % of it
// ((e_v + ½ a_max age) / v_max <= 0.61 for age <= 0.15 s).
TEST_F(LostPartGuardTest, CarriedOnGuardHoldsAHandWithinTheBoundsAndIsSmallerThanTheSpeedBall) {
  const LostPartParams p = carried_on();  // 1.6 m/s, 5 m/s², 0.6 m/s
  std::mt19937_64 rng(1517);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  auto unit = [&] { return Vec3(Vec3(u(rng), u(rng), u(rng)).normalized()); };
  auto clamp_speed = [&](const Vec3& v) {
    const double n = v.norm();
    return n > p.max_human_speed ? Vec3(v * (p.max_human_speed / n)) : v;
  };
  int checked = 0, early = 0, early_half = 0;
  for (int n = 0; n < 600; ++n) {
    const double t0 = 1.0, age0 = 0.05 * u01(rng);
    const Vec3 v_true = clamp_speed(1.6 * u01(rng) * unit());         // the hand's velocity at t0
    const Vec3 v_fused = v_true + p.velocity_error * u01(rng) * unit();  // the fusion's estimate
    LostPartGuard g(p);
    model::HumanBody out;
    const model::HumanBody fresh = body(t0, age0, false, v_fused);
    ASSERT_EQ(g.update(fresh, t0, out), Status::ok);
    const model::BodyCapsule& anchor = part_of(fresh, BodyPart::hand_right);
    // Truth from t0: each end point with its own piecewise-constant acceleration (|a| <= a_max,
    // a new one every 20-100 ms), speed kept <= v_max (clamping never adds acceleration).
    const double t = t0 + 0.6 * u01(rng);
    auto moved = [&](Vec3 x) {
      Vec3 v = v_true, a = p.max_human_acceleration * u01(rng) * unit();
      const double h = 1e-4;
      double next = 0.02 + 0.08 * u01(rng);
      for (double s = 0.0; s < t - t0; s += h) {
        if (s >= next) a = p.max_human_acceleration * u01(rng) * unit(), next += 0.02 + 0.08 * u01(rng);
        const Vec3 v1 = clamp_speed(v + h * a);
        x += 0.5 * h * (v + v1);
        v = v1;
      }
      return x;
    };
    const Vec3 ta = moved(anchor.capsule.a), tb = moved(anchor.capsule.b);
    if (g.update(body(t, 0.0, true), t, out) != Status::limited) continue;
    const model::BodyCapsule& guarded = part_of(out, BodyPart::hand_right);
    ASSERT_TRUE(guarded.guarded);
    const double growth = guarded.capsule.radius - anchor.capsule.radius;
    const double speed_growth = p.max_human_speed * (t - (t0 - age0));
    for (const Vec3& x : {ta, tb}) {
      const double d = model::closest_point_on_segment(x, guarded.capsule.a, guarded.capsule.b).distance;
      ASSERT_LE(d, growth + 1e-9) << "case " << n << ", lost for " << t - t0 << " s";
    }
    EXPECT_LE(growth, speed_growth + 1e-12) << n;
    if (t - t0 < 0.1) {
      ++early;
      early_half += growth < 0.8 * speed_growth ? 1 : 0;
    }
    ++checked;
  }
  EXPECT_GT(checked, 550);
  EXPECT_GT(early, 60);
  EXPECT_EQ(early_half, early);
}

// The motion the barrier is given is the guard's own: the centres' velocity and the radius's
// rate match the change between two updates 1 ms apart (the barrier's ḣ is then right).
TEST_F(LostPartGuardTest, CarriedOnGuardReportsItsOwnMotion) {
  for (const double lost_for : {0.05, 0.2, 0.4, 1.0}) {
    LostPartGuard g(carried_on());
    model::HumanBody out0, out1;
    const Vec3 v(0.9, -0.3, 0.1);
    ASSERT_EQ(g.update(body(1.0, 0.02, false, v), 1.0, out0), Status::ok);
    const double t = 1.0 + lost_for;
    ASSERT_EQ(g.update(body(t, 0.0, true), t, out0), Status::limited);
    ASSERT_EQ(g.update(body(t + 1e-3, 0.0, true), t + 1e-3, out1), Status::limited);
    const auto& h0 = part_of(out0, BodyPart::hand_right);
    const auto& h1 = part_of(out1, BodyPart::hand_right);
    // Over 1 ms a motion whose acceleration is at most a_max (5 m/s²) changes its rate by at
    // most 5e-3 m/s: the bound on the barrier's ḣ error from a rate 1 ms old.
    EXPECT_NEAR(((h1.capsule.a - h0.capsule.a) / 1e-3 - h0.velocity_a).norm(), 0.0, 5e-3)
        << lost_for;
    EXPECT_NEAR((h1.capsule.radius - h0.capsule.radius) / 1e-3, h0.radius_rate, 5e-3) << lost_for;
    EXPECT_GT(h0.radius_rate, 0.0);
    // Carried on: 0.05 s after the anchor (0.07 s of age) the extrapolated ball is inside the
    // speed ball (0.05 x 0.95 + 0.042 + 0.012 < 0.112 m), so it is the guard: anchor + v x 0.05 s.
    if (lost_for == 0.05) {
      const Vec3 a0 = part_of(body(1.0, 0.02, false, v), BodyPart::hand_right).capsule.a;
      EXPECT_NEAR((h0.capsule.a - (a0 + 0.05 * v)).norm(), 0.0, 1e-12);
    }
  }
}

// A hand lost again while it settles (its fused velocity the restarted filter's, not the
// hand's) is not carried on along that velocity: the speed ball from where it was seen.
TEST_F(LostPartGuardTest, AnAnchorTakenWhileSettlingIsNotCarriedOn) {
  LostPartGuard g(carried_on());
  model::HumanBody out;
  const Vec3 v(0.5, 0.0, 0.0);  // slow enough that the extrapolated ball is the guard early
  ASSERT_EQ(g.update(body(1.0, 0.0, false, v), 1.0, out), Status::ok);
  ASSERT_EQ(g.update(body(1.2, 0.0, true), 1.2, out), Status::limited);  // lost
  const model::HumanBody back = body(1.3, 0.0, false, v);  // seen again: settling to 1.5 s
  ASSERT_EQ(g.update(back, 1.3, out), Status::limited);
  ASSERT_EQ(g.update(body(1.4, 0.0, true), 1.4, out), Status::limited);  // lost while settling
  const auto& h = part_of(out, BodyPart::hand_right);
  const auto& h0 = part_of(back, BodyPart::hand_right);
  EXPECT_EQ(h.capsule.a, h0.capsule.a);
  EXPECT_NEAR(h.capsule.radius, h0.capsule.radius + 1.6 * 0.1, 1e-12);
  EXPECT_EQ(h.radius_rate, 1.6);
  // After settling, a fresh anchor is carried on again.
  ASSERT_EQ(g.update(body(1.6, 0.0, false, v), 1.6, out), Status::limited);  // back, settling
  ASSERT_EQ(g.update(body(1.81, 0.0, false, v), 1.81, out), Status::ok);      // settled
  ASSERT_EQ(g.update(body(1.86, 0.0, true), 1.86, out), Status::limited);
  const Vec3 a0 = part_of(body(1.81, 0.0, false, v), BodyPart::hand_right).capsule.a;
  EXPECT_NEAR((part_of(out, BodyPart::hand_right).capsule.a - (a0 + 0.05 * v)).norm(), 0.0, 1e-12);
}

/// The body at time t with the right wrist and hand lost (hidden from both cameras), the rest
/// as `frame` moved by `offset` and fused at velocity v; every joint measured now.
model::HumanBody forearm_lost(const model::HumanModel& human, const model::SkeletonFrame& frame,
                              double t, const Vec3& v = Vec3::Zero(),
                              const Vec3& offset = Vec3::Zero()) {
  model::SkeletonFrame f = frame;
  f.stamp = t;
  for (auto& x : f.position) x += offset;
  model::SkeletonMotion m;
  m.velocity.fill(v);
  for (SkeletonJoint j : {SkeletonJoint::wrist_right, SkeletonJoint::hand_right}) {
    f.valid[static_cast<std::size_t>(model::index(j))] = false;
    m.age[static_cast<std::size_t>(model::index(j))] = kInf;
  }
  model::HumanBody b;
  model::build_human_body(human, f, &m, b);
  return b;
}

/// How far a true end point sticks out of its guarded capsule, as the safety runner's
/// `*_max_guard_escape_mm` measures it (both capsules with the same radius here): > 0 escaped.
double escape(const model::BodyCapsule& guarded, double true_radius, const Vec3& x) {
  return model::closest_point_on_segment(x, guarded.capsule.a, guarded.capsule.b).distance -
         (guarded.capsule.radius - true_radius);
}

// The chain bound: with the wrist and hand hidden and the elbow seen, the hidden hand is within
// forearm + hand (+ 2 cm a bone) of the live elbow, the wrist within forearm + 2 cm. Seeded
// random forearm motions (the elbow moved up to 0.3 m, the forearm turned about it in any way,
// at any age of loss up to 2 s) stay inside the guard; after 0.5 s of loss the guard no longer
// grows with age (forearm + hand + 4 cm = 0.38 m, where the speed ball is 0.8 m and more); a
// hand put beyond the forearm's reach is flagged by the escape measure (the test can fail).
TEST_F(LostPartGuardTest, ChainBoundHoldsAHiddenHandWithinForearmReachOfTheSeenElbow) {
  for (const bool carry : {false, true}) {
    LostPartParams p = carry ? carried_on() : speed_only();
    p.chain.enabled = true;
    std::mt19937_64 rng(1518);
    std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
    auto unit = [&] { return Vec3(Vec3(u(rng), u(rng), u(rng)).normalized()); };
    const auto ei = static_cast<std::size_t>(model::index(SkeletonJoint::elbow_right));
    const auto wi = static_cast<std::size_t>(model::index(SkeletonJoint::wrist_right));
    const auto hi = static_cast<std::size_t>(model::index(SkeletonJoint::hand_right));
    const double l_fa = model::reference_bone_length(human, SkeletonJoint::elbow_right,
                                                     SkeletonJoint::wrist_right);
    const double l_h = model::reference_bone_length(human, SkeletonJoint::wrist_right,
                                                    SkeletonJoint::hand_right);
    const double r_hand = human.part_radius(BodyPart::hand_right);
    int checked = 0, late = 0, flagged = 0;
    for (int n = 0; n < 300; ++n) {
      LostPartGuard g(p);
      g.set_bone_lengths(human.bone_length);
      model::HumanBody out;
      ASSERT_EQ(g.update(body(1.0, 0.0, false), 1.0, out), Status::ok);
      const double t = 1.0 + 0.15 + 1.85 * u01(rng);
      // The truth at t: the elbow moved (and seen there), the forearm and hand turned about it.
      const Vec3 offset = 0.3 * u01(rng) * unit();
      const Vec3 elbow = frame.position[ei] + offset;
      const Eigen::AngleAxisd turn(M_PI * u(rng), unit());
      const Vec3 wrist = elbow + turn * (frame.position[wi] - frame.position[ei]);
      const Vec3 hand = elbow + turn * (frame.position[hi] - frame.position[ei]);
      // Only motions within the guard's other assumptions (no faster than v_max from the
      // anchor; carried on: within ½ a_max age² of it, the fused velocity 0 being exact).
      const double age = t - 1.0;
      const double bound = carry ? std::min(1.6 * age, 0.6 * age + 2.5 * age * age) : 1.6 * age;
      if ((wrist - frame.position[wi]).norm() > bound || (hand - frame.position[hi]).norm() > bound ||
          offset.norm() > bound)
        continue;
      ++checked;
      const Status st = g.update(forearm_lost(human, frame, t, Vec3::Zero(), offset), t, out);
      ASSERT_EQ(st, Status::limited) << n;
      const model::BodyCapsule& gh = part_of(out, BodyPart::hand_right);
      const model::BodyCapsule& gf = part_of(out, BodyPart::forearm_right);
      ASSERT_TRUE(gh.guarded && gf.guarded);
      for (const Vec3& x : {wrist, hand}) ASSERT_LE(escape(gh, r_hand, x), 1e-9) << n;
      for (const Vec3& x : {elbow, wrist})
        ASSERT_LE(escape(gf, human.part_radius(BodyPart::forearm_right), x), 1e-9) << n;
      // The forearm's elbow end is the seen elbow itself.
      EXPECT_NEAR((gf.capsule.a - elbow).norm(), 0.0, 1e-12);
      if (t - 1.0 >= 0.5) {
        ++late;
        EXPECT_LE(gh.capsule.radius - r_hand, l_fa + l_h + 2 * p.chain.length_margin + 1e-12);
      }
      // A hand 10 cm beyond the forearm's reach (a bone the model does not have) escapes.
      const Vec3 too_far = elbow + (l_fa + l_h + 2 * p.chain.length_margin + 0.1) * unit();
      if (t - 1.0 >= 0.5) flagged += escape(gh, r_hand, too_far) > 0.0 ? 1 : 0;
    }
    EXPECT_GT(checked, 200);
    EXPECT_GT(late, 150);
    EXPECT_EQ(flagged, late) << "carry " << carry;
  }
}

// The chain ball moves with the elbow: 1 s into a loss (the chain binds), the hidden hand's
// guard rides with the elbow's fused velocity and no longer grows; the barrier's inputs match
// the change between two updates 1 ms apart. Without bone lengths (or chain: {enabled: false})
// the guard is the speed ball, as before.
TEST_F(LostPartGuardTest, ChainBoundMovesWithTheElbowAndIsOffWithoutBoneLengths) {
  const Vec3 v(0.4, -0.2, 0.1);
  LostPartParams p = speed_only();
  p.chain.enabled = true;
  LostPartGuard g(p), none(p);
  g.set_bone_lengths(human.bone_length);
  model::HumanBody out0, out1, plain;
  ASSERT_EQ(g.update(body(1.0, 0.0, false), 1.0, out0), Status::ok);
  ASSERT_EQ(none.update(body(1.0, 0.0, false), 1.0, plain), Status::ok);
  ASSERT_EQ(g.update(forearm_lost(human, frame, 2.0, v, v), 2.0, out0), Status::limited);
  ASSERT_EQ(g.update(forearm_lost(human, frame, 2.001, v, 1.001 * v), 2.001, out1),
            Status::limited);
  const auto& h0 = part_of(out0, BodyPart::hand_right);
  const auto& h1 = part_of(out1, BodyPart::hand_right);
  EXPECT_NEAR((h0.velocity_b - v).norm(), 0.0, 1e-6);
  EXPECT_NEAR(((h1.capsule.b - h0.capsule.b) / 1e-3 - h0.velocity_b).norm(), 0.0, 1e-6);
  EXPECT_NEAR(h0.radius_rate, 0.0, 1e-6);
  EXPECT_NEAR(h1.capsule.radius, h0.capsule.radius, 1e-9);
  // The same loss without bone lengths: the speed ball, 1.6 m/s x 1 s.
  ASSERT_EQ(none.update(forearm_lost(human, frame, 2.0, v, v), 2.0, plain), Status::limited);
  EXPECT_NEAR(part_of(plain, BodyPart::hand_right).capsule.radius,
              human.part_radius(BodyPart::hand_right) + 1.6, 1e-12);
  EXPECT_EQ(part_of(plain, BodyPart::hand_right).radius_rate, 1.6);
  // Bad bone lengths are a ConfigError.
  auto bones = human.bone_length;
  bones[4] = -0.26;
  EXPECT_THROW(g.set_bone_lengths(bones), ConfigError);
}

TEST_F(LostPartGuardTest, UpdateDoesNotAllocate) {
  LostPartParams chained;
  chained.chain.enabled = true;
  LostPartGuard g(chained);
  g.set_bone_lengths(human.bone_length);
  model::HumanBody out;
  const model::HumanBody a = body(1.0, 0.0, false), b = body(1.2, 0.0, true);
  g.update(a, 1.0, out);
  MallocGuard m;
  for (int k = 0; k < 100; ++k) g.update(k % 2 ? a : b, 1.0 + 0.01 * k, out);
  EXPECT_EQ(m.count(), 0);
}

}  // namespace
}  // namespace tandem::safety
