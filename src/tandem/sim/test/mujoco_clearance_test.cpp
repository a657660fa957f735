#include "tandem/sim/mujoco_clearance.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/model/capsule_cover.hpp"
#include "tandem/model/capsule_distance.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/model/kinematics.hpp"
#include "tandem/sim/cell.hpp"

namespace tandem::sim {
namespace {

using model::BodyPart;
using model::SkeletonJoint;

struct Fixture {
  model::RobotDescription robot = model::load_robot(model::find_robot_file("ur5"));
  model::HumanModel human = model::load_human(model::find_human_file("default"));
};

/// Smallest distance between the description's link capsules (placed by KDL) and the person's
/// capsules (our capsule_distance): the figure the safety layer's model gives.
double capsule_model_distance(const model::RobotDescription& robot, const model::Kinematics& kin,
                              const JointVec& q, const model::HumanBody& body) {
  double best = kInf;
  for (int i = 0; i < robot.dof(); ++i) {
    const auto& j = robot.joints[static_cast<std::size_t>(i)];
    if (!j.capsule) continue;
    const Pose X = kin.fk_link(q, i);
    const model::Capsule c{X * j.capsule->a, X * j.capsule->b, j.capsule->radius};
    for (const auto& p : body.parts)
      if (p.usable) best = std::min(best, model::capsule_distance(c, p.capsule).distance);
  }
  return best;
}

// Two independent computations of the robot-person clearance: MuJoCo's forward kinematics and
// capsule-capsule collision function on the generated model, and KDL with our capsule
// distance. Without a tool both see the same capsules, so over seeded random postures and
// people within the margin they agree to 1e-6 m (rounding of the two kinematics).
TEST(MujocoClearance, AgreesWithTheCapsuleModelOnTheRobotsLinks) {
  Fixture f;
  Cell cell(f.robot, std::nullopt, CellParams{});
  MujocoClearance mj(cell.mjcf(), f.robot.dof(), f.human, 0.5);
  EXPECT_EQ(mj.unsupported_pairs(), 0);
  const model::Kinematics kin(f.robot);
  std::mt19937_64 rng(2215);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int n = 0; n < 300; ++n) {
    JointVec q = f.robot.home;
    for (int i = 0; i < q.size(); ++i) q[i] += 1.2 * u(rng);
    const Pose X{Vec3(0.55 + 0.3 * u(rng), 0.4 * u(rng), -0.8 + 0.2 * u(rng)),
                 Quat(Eigen::AngleAxisd(3.0 * u(rng), Vec3::UnitZ()))};
    const model::SkeletonFrame person = model::standing_skeleton(f.human, X);
    model::HumanBody body;
    model::build_human_body(f.human, person, nullptr, body);
    const double ours = capsule_model_distance(f.robot, kin, q, body);
    const double theirs = mj.distance(q, person);
    if (ours >= 0.5) {
      EXPECT_DOUBLE_EQ(theirs, 0.5) << "case " << n;  // nothing within the margin
      continue;
    }
    ASSERT_NEAR(theirs, ours, 1e-6) << "case " << n;
    ++compared;
  }
  EXPECT_GT(compared, 60);
  MallocGuard g;
  mj.distance(f.robot.home, model::standing_skeleton(f.human));
  EXPECT_EQ(g.count(), 0);
}

// With the gripper, MuJoCo measures its real housing box: a hand held 50 mm beside the housing
// face (tool x axis) is 50 mm away (the closed form for a capsule beside a box face), while the
// covering capsule the barrier uses (radius sqrt(42.5^2 + 30^2) = 52.0 mm instead of the
// 42.5 mm half width) is 9.5 mm nearer.
TEST(MujocoClearance, MeasuresTheToolsRealShapes) {
  Fixture f;
  const model::ToolDescription tool = model::load_tool(model::find_tool_file("gripper"));
  Cell cell(f.robot, tool, CellParams{});
  MujocoClearance mj(cell.mjcf(), f.robot.dof(), f.human, 0.5);
  const model::Kinematics kin(f.robot);
  const JointVec q = f.robot.home;
  const Pose X_tool =
      kin.fk_link(q, f.robot.dof() - 1) * f.robot.flange * f.robot.flange_to_tool_mount();
  const double r_hand = f.human.part_radius(BodyPart::hand_right);
  // Only the right hand is seen: a capsule parallel to the tool's y axis, beside the housing.
  model::SkeletonFrame person;
  person.valid.fill(false);
  const auto w = static_cast<std::size_t>(model::index(SkeletonJoint::wrist_right));
  const auto h = static_cast<std::size_t>(model::index(SkeletonJoint::hand_right));
  const double x = 0.0425 + 0.05 + r_hand;
  person.position[w] = X_tool * Vec3(x, -0.01, 0.06);
  person.position[h] = X_tool * Vec3(x, 0.01, 0.06);
  person.valid[w] = person.valid[h] = true;
  EXPECT_NEAR(mj.distance(q, person), 0.05, 1e-6);
  const model::Capsule hand{person.position[w], person.position[h], r_hand};
  const model::Capsule cover = [&] {
    model::Capsule c = model::covering_capsule(tool.shapes[1]);
    c.a = X_tool * c.a;
    c.b = X_tool * c.b;
    return c;
  }();
  EXPECT_NEAR(model::capsule_distance(hand, cover).distance, 0.05 - (0.052 - 0.0425), 2e-4);
  // Nothing seen: the margin; NaN joints: NaN.
  person.valid.fill(false);
  EXPECT_DOUBLE_EQ(mj.distance(q, person), 0.5);
  JointVec bad = q;
  bad[0] = kNaN;
  EXPECT_TRUE(std::isnan(mj.distance(bad, person)));
}

}  // namespace
}  // namespace tandem::sim
