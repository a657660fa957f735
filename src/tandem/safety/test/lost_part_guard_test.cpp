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
  /// The body at time t with every joint measured `age` s ago, optionally the right hand lost.
  model::HumanBody body(double t, double age, bool hand_lost) {
    model::SkeletonFrame f = frame;
    f.stamp = t;
    model::SkeletonMotion m;
    m.age.fill(age);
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
  LostPartGuard g;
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
  LostPartGuard g;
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
  LostPartGuard g;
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
  LostPartParams p;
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
    LostPartGuard g;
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

TEST_F(LostPartGuardTest, UpdateDoesNotAllocate) {
  LostPartGuard g;
  model::HumanBody out;
  const model::HumanBody a = body(1.0, 0.0, false), b = body(1.2, 0.0, true);
  g.update(a, 1.0, out);
  MallocGuard m;
  for (int k = 0; k < 100; ++k) g.update(k % 2 ? a : b, 1.0 + 0.01 * k, out);
  EXPECT_EQ(m.count(), 0);
}

}  // namespace
}  // namespace tandem::safety
