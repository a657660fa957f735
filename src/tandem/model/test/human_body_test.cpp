#include "tandem/model/human_body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tandem/core/config.hpp"
#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/numbers.hpp"

namespace tandem::model {
namespace {

HumanModel default_human() { return load_human(find_human_file("default")); }

const Vec3& joint(const SkeletonFrame& f, SkeletonJoint j) {
  return f.position[static_cast<std::size_t>(index(j))];
}

TEST(HumanBody, DefaultPersonLoadsWithPlausibleValues) {
  const HumanModel h = default_human();
  EXPECT_EQ(h.name, "default");
  EXPECT_FALSE(h.sources.empty());
  for (double r : h.radius) {
    EXPECT_GT(r, 0.03);
    EXPECT_LT(r, 0.25);
  }
  // Sides alike; the torso is the widest part, the forearm thinner than the upper arm.
  EXPECT_EQ(h.part_radius(BodyPart::forearm_left), h.part_radius(BodyPart::forearm_right));
  EXPECT_GT(h.part_radius(BodyPart::torso), h.part_radius(BodyPart::head));
  EXPECT_GT(h.part_radius(BodyPart::upper_arm_left), h.part_radius(BodyPart::forearm_left));
  // Stacking the vertical bones (ankle height 0.039 H, shin, thigh, spine, neck, head radius)
  // gives back the stated height within 5 %: the lengths are consistent with each other.
  using J = SkeletonJoint;
  const double stack = 0.039 * h.height + reference_bone_length(h, J::knee_left, J::ankle_left) +
                       reference_bone_length(h, J::hip_left, J::knee_left) +
                       reference_bone_length(h, J::pelvis, J::neck) +
                       reference_bone_length(h, J::neck, J::head) + h.part_radius(BodyPart::head);
  EXPECT_NEAR(stack, h.height, 0.05 * h.height);
  // Arm span (fingertips ~ 0.06 beyond the hand joint) is about the height (da Vinci / Winter).
  const double span = 2.0 * (reference_bone_length(h, J::neck, J::shoulder_left) +
                             reference_bone_length(h, J::shoulder_left, J::elbow_left) +
                             reference_bone_length(h, J::elbow_left, J::wrist_left) +
                             reference_bone_length(h, J::wrist_left, J::hand_left) + 0.11);
  EXPECT_NEAR(span, h.height, 0.1 * h.height);
  EXPECT_EQ(reference_bone_length(h, J::head, J::pelvis), -1.0);  // not a bone
  EXPECT_EQ(reference_bone_length(h, J::head, J::neck),
            reference_bone_length(h, J::neck, J::head));  // either order
}

TEST(HumanBody, BadFilesAreConfigErrors) {
  const std::string good = R"(
name: t
height: 1.7
radii: {head: 0.1, torso: 0.15, upper_arm: 0.05, forearm: 0.04, hand: 0.07, thigh: 0.08, shin: 0.05}
bones: {spine: 0.5, neck: 0.2, shoulder: 0.2, upper_arm: 0.3, forearm: 0.25, hand: 0.08, hip: 0.1, thigh: 0.4, shin: 0.4}
)";
  EXPECT_NO_THROW(parse_human_yaml(good, "good.yaml"));
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_THROW(parse_human_yaml(with("hand: 0.07", "hand: 70"), "mm.yaml"), ConfigError);
  EXPECT_THROW(parse_human_yaml(with("shin: 0.05", "shank: 0.05"), "key.yaml"), ConfigError);
  EXPECT_THROW(parse_human_yaml(with("thigh: 0.4", "thigh: -0.4"), "neg.yaml"), ConfigError);
  EXPECT_THROW(parse_human_yaml(with("height: 1.7", "height: 170"), "h.yaml"), ConfigError);
  EXPECT_THROW(parse_human_yaml(good + "colour: red\n", "extra.yaml"), ConfigError);
  try {
    parse_human_yaml(with("hand: 0.07", "hand: 70"), "mm.yaml");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "mm.yaml");
    EXPECT_NE(e.key().find("hand"), std::string::npos);
  }
  EXPECT_THROW(find_human_file("nobody_of_that_name"), ConfigError);
}

TEST(HumanBody, CapsulesRunBetweenTheirJointsWithTheModelRadii) {
  const HumanModel h = default_human();
  Pose X;
  X.position = Vec3(1.0, -0.5, 0.0);
  X.orientation = Quat(Eigen::AngleAxisd(0.7, Vec3::UnitZ()));
  const SkeletonFrame s = standing_skeleton(h, X, 3.0);
  HumanBody body;
  ASSERT_EQ(build_human_body(h, s, nullptr, body), Status::ok);
  EXPECT_EQ(body.stamp, 3.0);
  EXPECT_EQ(body.usable_count(), kBodyParts);
  for (int i = 0; i < kBodyParts; ++i) {
    const auto& c = body.parts[static_cast<std::size_t>(i)];
    const auto& def = kBodyPartJoints[static_cast<std::size_t>(i)];
    EXPECT_EQ(c.capsule.a, joint(s, def.from));
    EXPECT_EQ(c.capsule.b, joint(s, def.to));
    EXPECT_EQ(c.capsule.radius, h.radius[static_cast<std::size_t>(i)]);
    EXPECT_EQ(c.velocity(0.3), Vec3::Zero());
  }
  // The standing skeleton honours every reference bone length, and stands on the floor.
  for (std::size_t b = 0; b < kBones.size(); ++b)
    EXPECT_NEAR((joint(s, kBones[b].to) - joint(s, kBones[b].from)).norm(), h.bone_length[b],
                1e-12);
  EXPECT_NEAR(joint(s, SkeletonJoint::ankle_left).z(), 0.039 * h.height, 1e-12);
  EXPECT_GT(joint(s, SkeletonJoint::head).z(), 1.4);
}

TEST(HumanBody, MissingOrNonFiniteJointsMakeTheirCapsulesUnusable) {
  const HumanModel h = default_human();
  SkeletonFrame s = standing_skeleton(h);
  s.valid[static_cast<std::size_t>(index(SkeletonJoint::elbow_left))] = false;
  s.position[static_cast<std::size_t>(index(SkeletonJoint::knee_right))].x() = kNaN;
  HumanBody body;
  EXPECT_EQ(build_human_body(h, s, nullptr, body), Status::limited);
  EXPECT_FALSE(body.part(BodyPart::upper_arm_left).usable);
  EXPECT_FALSE(body.part(BodyPart::forearm_left).usable);
  EXPECT_FALSE(body.part(BodyPart::thigh_right).usable);
  EXPECT_FALSE(body.part(BodyPart::shin_right).usable);
  EXPECT_TRUE(body.part(BodyPart::hand_left).usable);
  EXPECT_EQ(body.usable_count(), kBodyParts - 4);
  for (const auto& c : body.parts) {  // nothing non-finite leaks out
    EXPECT_TRUE(c.capsule.a.allFinite());
    EXPECT_TRUE(c.capsule.b.allFinite());
  }
  // A NaN velocity also disables the capsule.
  SkeletonMotion m;
  m.velocity[static_cast<std::size_t>(index(SkeletonJoint::head))] = Vec3(kNaN, 0, 0);
  s = standing_skeleton(h);
  EXPECT_EQ(build_human_body(h, s, &m, body), Status::limited);
  EXPECT_FALSE(body.part(BodyPart::head).usable);
  EXPECT_TRUE(body.part(BodyPart::torso).usable);
  // Nothing valid: invalid_input, nothing usable.
  s.valid.fill(false);
  EXPECT_EQ(build_human_body(h, s, nullptr, body), Status::invalid_input);
  EXPECT_EQ(body.usable_count(), 0);
}

TEST(HumanBody, InterpolatedEndpointMotionIsRigidBodyPropagationOfEq622) {
  // A forearm rotating and translating rigidly: a(t) = c(t) + R(t) a0, with c, R analytic.
  // Endpoint velocities/accelerations are exact; the interpolated point motion must equal
  // eq. (6.22), v_a + w x (x - x_a), a_a + w x (w x r) + alpha x r, and finite differences.
  const Vec3 a0(0.1, 0.0, 0.0), b0(0.35, 0.05, -0.02);
  auto pose = [](double t) {
    Pose X;
    X.position = Vec3(0.3 * t, 0.1 * std::sin(2 * t), 0.05 * t * t);
    const Vec3 axis = Vec3(0.3, -0.5, 0.8).normalized();
    X.orientation = Quat(Eigen::AngleAxisd(0.9 * t + 0.4 * t * t, axis));
    return X;
  };
  const double t0 = 0.7, h = 1e-4;
  auto at = [&](const Vec3& p0, double t) -> Vec3 { return pose(t) * p0; };
  auto vel = [&](const Vec3& p0, double t) -> Vec3 {
    return (at(p0, t + h) - at(p0, t - h)) / (2 * h);
  };
  auto acc = [&](const Vec3& p0, double t) -> Vec3 {
    return (at(p0, t + h) - 2 * at(p0, t) + at(p0, t - h)) / (h * h);
  };
  HumanModel m = default_human();
  SkeletonFrame s = standing_skeleton(m);
  SkeletonMotion motion;
  const auto ie = static_cast<std::size_t>(index(SkeletonJoint::elbow_left));
  const auto iw = static_cast<std::size_t>(index(SkeletonJoint::wrist_left));
  s.position[ie] = at(a0, t0);
  s.position[iw] = at(b0, t0);
  motion.velocity[ie] = vel(a0, t0);
  motion.velocity[iw] = vel(b0, t0);
  motion.acceleration[ie] = acc(a0, t0);
  motion.acceleration[iw] = acc(b0, t0);
  HumanBody body;
  build_human_body(m, s, &motion, body);
  const BodyCapsule& c = body.part(BodyPart::forearm_left);
  ASSERT_TRUE(c.usable);
  // Angular velocity and acceleration of the bone from the rotation (finite differences).
  auto omega = [&](double t) -> Vec3 {
    const Mat3 Rd = (pose(t + h).rotation() - pose(t - h).rotation()) / (2 * h);
    const Mat3 W = Rd * pose(t).rotation().transpose();
    return {W(2, 1), W(0, 2), W(1, 0)};
  };
  const Vec3 w = omega(t0);
  const Vec3 alpha = (omega(t0 + h) - omega(t0 - h)) / (2 * h);
  for (double t : {0.0, 0.25, 0.6, 1.0}) {
    const Vec3 p0 = a0 + t * (b0 - a0);
    const Vec3 r = c.point(t) - c.capsule.a;
    EXPECT_NEAR((c.point(t) - at(p0, t0)).norm(), 0.0, 1e-12);
    const Vec3 v622 = c.velocity_a + w.cross(r);
    const Vec3 a622 = c.acceleration_a + w.cross(w.cross(r)) + alpha.cross(r);
    EXPECT_NEAR((c.velocity(t) - v622).norm(), 0.0, 1e-6);
    EXPECT_NEAR((c.velocity(t) - vel(p0, t0)).norm(), 0.0, 1e-6);
    EXPECT_NEAR((c.acceleration(t) - a622).norm(), 0.0, 1e-4);
    EXPECT_NEAR((c.acceleration(t) - acc(p0, t0)).norm(), 0.0, 1e-4);
  }
}

TEST(HumanBody, BuildDoesNotAllocate) {
  const HumanModel h = default_human();
  const SkeletonFrame s = standing_skeleton(h);
  SkeletonMotion m;
  HumanBody body;
  MallocGuard g;
  const Status st = build_human_body(h, s, &m, body);
  EXPECT_EQ(g.count(), 0);
  EXPECT_EQ(st, Status::ok);
}

}  // namespace
}  // namespace tandem::model
