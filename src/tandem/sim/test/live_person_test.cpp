#include "tandem/sim/live_person.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tandem/model/skeleton.hpp"

namespace tandem::sim {
namespace {

constexpr double kDt = 0.001;

/// Steps `p` at 1 kHz from t0 to t1 with the tool at tool(t).
template <class F>
void run(LivePerson& p, double t0, double t1, F tool) {
  for (long k = std::lround(t0 / kDt); k <= std::lround(t1 / kDt); ++k) {
    const double t = k * kDt;
    p.step(t, tool(t), {});
  }
}

const Vec3 kTool{0.45, 0.0, 0.25};

// The reach laws of sim/reaching_human (issue 18): every reach takes 0.5-1.5 s and its hand
// peaks below ~1 m/s (1.6 m/s with tremor, the bound reaching_human's tests use), over many
// reaches of several people; the reach ends where it aimed.
TEST(LivePerson, ReachTimingAndPeakSpeedStayWithinTheStatedRanges) {
  int reaches = 0;
  double peak = 0.0;
  for (int seed = 1; seed <= 4; ++seed) {
    LivePersonParams p;
    p.seed = seed;
    LivePerson person(p);
    std::size_t checked = 0;
    for (long k = 0; k <= 60000; ++k) {
      const double t = k * kDt;
      person.step(t, kTool, {});
      const auto& rs = person.reaches();
      // Just after a reach has ended (the plan still the reach's): the hand is where it aimed.
      if (rs.size() > checked && rs.back().t_end > 0.0 && t >= rs.back().t_end + 0.02) {
        EXPECT_LT((person.hand(t) - rs.back().to).norm(), 0.005) << "reach " << rs.back().index;
        checked = rs.size();
      }
    }
    for (const LiveReach& r : person.reaches()) {
      if (r.t_end <= 0.0) continue;
      ++reaches;
      EXPECT_GE(r.duration, 0.5 - 1e-9);
      EXPECT_LE(r.duration, 1.5 + 1e-9);
      EXPECT_GT(r.peak_speed, 0.1);
      peak = std::max(peak, r.peak_speed);
    }
  }
  EXPECT_GT(reaches, 40);
  EXPECT_LT(peak, 1.6);
}

// A reach for the tool aims at its live position every step: with the tool moving at 0.2 m/s
// the hand arrives at the tool's position at the arrival (less the standoff), not where the
// tool was when the reach began.
TEST(LivePerson, RetargetingFollowsAMovingTool) {
  LivePersonParams p;
  p.script = {-1};
  p.seed = 3;
  LivePerson person(p);
  auto tool = [](double t) { return Vec3(0.45, -0.3 + 0.2 * t, 0.25); };
  run(person, 0.0, 8.0, tool);
  ASSERT_GE(person.reaches().size(), 1u);
  const LiveReach& r = person.reaches().front();
  ASSERT_EQ(r.target, LiveTarget::tool);
  ASSERT_GT(r.t_end, 0.0);
  const Vec3 at_end = tool(r.t_end - kDt);
  const double to_tool = (at_end - r.to).norm();
  EXPECT_NEAR(to_tool, p.tool_standoff, 0.005);
  // Where it would have arrived aiming at the tool of the reach's start: 0.2 m/s x ~1 s away.
  const Vec3 at_start = tool(r.t_start);
  const Vec3 first_aim = at_start - p.tool_standoff * (at_start - r.from).normalized();
  EXPECT_GT((first_aim - r.to).norm(), 0.08);
}

TEST(LivePerson, SameSeedSamePersonOtherSeedOtherPerson) {
  LivePersonParams p;
  p.seed = 7;
  LivePerson a(p), b(p);
  p.seed = 8;
  LivePerson c(p);
  double diff_ab = 0.0, diff_ac = 0.0;
  for (long k = 0; k <= 20000; ++k) {
    const double t = k * kDt;
    a.step(t, kTool, {});
    b.step(t, kTool, {});
    c.step(t, kTool, {});
    if (k % 100 != 0) continue;
    const model::SkeletonFrame fa = a.skeleton(t), fb = b.skeleton(t), fc = c.skeleton(t);
    for (int j = 0; j < model::kSkeletonJoints; ++j) {
      diff_ab = std::max(diff_ab, (fa.position[j] - fb.position[j]).norm());
      diff_ac = std::max(diff_ac, (fa.position[j] - fc.position[j]).norm());
    }
  }
  EXPECT_EQ(diff_ab, 0.0);
  EXPECT_GT(diff_ac, 0.05);
}

// The arm keeps its bone lengths, and its hand joint is the planned hand while it is in reach.
TEST(LivePerson, ArmKeepsItsBonesAndTheHandIsWherePlanned) {
  LivePersonParams p;
  p.seed = 2;
  LivePerson person(p);
  const auto bones = default_adult_bone_lengths();
  using J = model::SkeletonJoint;
  auto bone = [&](J from, J to) {
    for (std::size_t b = 0; b < model::kBones.size(); ++b)
      if (model::kBones[b].from == from && model::kBones[b].to == to) return bones[b];
    return 0.0;
  };
  const double upper = bone(J::shoulder_right, J::elbow_right),
               fore = bone(J::elbow_right, J::wrist_right);
  int in_reach = 0;
  for (long k = 0; k <= 30000; ++k) {
    const double t = k * kDt;
    person.step(t, kTool, {});
    if (k % 50 != 0) continue;
    const model::SkeletonFrame f = person.skeleton(t);
    const Vec3 S = f.position[model::index(J::shoulder_right)],
               E = f.position[model::index(J::elbow_right)],
               W = f.position[model::index(J::wrist_right)],
               H = f.position[model::index(J::hand_right)];
    EXPECT_NEAR((E - S).norm(), upper, 1e-9);
    EXPECT_NEAR((W - E).norm(), fore, 1e-9);
    if ((H - person.hand(t)).norm() < 1e-9) ++in_reach;
    for (int j = 0; j < model::kSkeletonJoints; ++j) EXPECT_TRUE(f.position[j].allFinite());
  }
  EXPECT_GT(in_reach, 500);  // of 601 samples: the targets are mostly within the arm's reach
}

// A robot point on the straight hand path makes the person wait; once it moves away the reach
// starts. A robot that stays is gone round after max_wait.
TEST(LivePerson, WaitsForTheRobotOrGoesRound) {
  LivePersonParams p;
  p.script = {0};
  p.seed = 1;
  LivePerson probe(p);
  // On the straight path, beyond what the hand leaves (in_the_way + 0.1 m from the start).
  const Vec3 mid = probe.home() + 0.8 * (probe.objects()[0] - probe.home());
  {
    LivePerson person(p);
    for (long k = 0; k <= 8000; ++k) {
      const double t = k * kDt;
      const std::vector<Vec3> robot = {t < 2.3 ? mid : Vec3(0.0, 0.0, 1.0)};
      person.step(t, kTool, robot);
    }
    ASSERT_GE(person.reaches().size(), 1u);
    const LiveReach& r = person.reaches().front();
    EXPECT_TRUE(r.waited);
    EXPECT_FALSE(r.went_round);
    EXPECT_NEAR(r.t_start, 2.3, 0.002);
  }
  {
    LivePerson person(p);
    double top = -1.0;  // of the hand during the first reach
    for (long k = 0; k <= 8000; ++k) {
      const double t = k * kDt;
      person.step(t, kTool, {mid});
      const auto& rs = person.reaches();
      if (rs.size() == 1 && person.moving()) top = std::max(top, person.hand(t).z());
    }
    const LiveReach& r = person.reaches().front();
    EXPECT_TRUE(r.waited);
    EXPECT_TRUE(r.went_round);
    EXPECT_NEAR(r.t_start - r.t_request, p.max_wait, 0.002);
    EXPECT_GT(top, mid.z() + 0.15);  // round, over the blocked point
  }
}

TEST(LivePerson, BadScriptIsAConfigError) {
  LivePersonParams p;
  p.script = {5};
  EXPECT_THROW(LivePerson person(p), ConfigError);
  p = LivePersonParams();
  p.rest_min = 3.0;
  EXPECT_THROW(LivePerson person(p), ConfigError);
}

}  // namespace
}  // namespace tandem::sim
