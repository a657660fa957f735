#include "tandem/interaction/walkthrough.hpp"

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/motion/taught_path.hpp"

namespace tandem::interaction {
namespace {

/// A UR5 with the spray gun fed the wrench its tool puts on the sensor (gravity and inertia, from
/// a second estimator following the same joints) plus a hand push: the cycle is exercised
/// without the simulator (kinematics closes the loop: the measured joints are the commanded ones).
struct Rig {
  model::RobotDescription robot = model::load_robot(model::find_robot_file("ur5"));
  model::ToolDescription tool = model::load_tool(model::find_tool_file("spray_gun"));
  WalkthroughParams params;
  std::unique_ptr<WalkthroughController> wt;
  std::unique_ptr<ContactSensing> truth;
  JointVec q;
  Rig() {
    params.admittance.axes_enabled << 1, 1, 1, 0, 0, 0;
    wt = std::make_unique<WalkthroughController>(robot, tool, params);
    truth = std::make_unique<ContactSensing>(robot, tool, params.sensing);
    q = robot.home;
    truth->reset(q);
    wt->reset(q, load(q, Vec3::Zero()));
  }
  /// Reading at q with a hand force F_W (world) at the sensor origin. `moving`: include the
  /// tool's inertial load for the motion so far (call once per period).
  Wrench load(const JointVec& qq, const Vec3& F_W, bool moving = false) {
    SensorMotion m;
    const Pose X_WS = truth->kinematics().fk(qq) * truth->sensor_to_tcp().inverse();
    m.gravity = X_WS.orientation.conjugate() * gravity_world();
    if (moving) {
      ContactReading r;
      truth->update(qq, Wrench{}, true, 0.001, r);
      m = r.motion;
    }
    Wrench w = truth->compensation().tool_load(m);
    w.force += X_WS.orientation.conjugate() * F_W;
    return w;
  }
  Status step(const Vec3& F_W, WalkthroughOutput& out, bool enabling = true) {
    WalkthroughInput in{q, load(q, F_W, true), true, enabling, 0.001};
    const Status s = wt->update(in, out);
    q = out.q_command;
    return s;
  }
};

TEST(Walkthrough, PushMovesTheTcpAlongTheForce) {
  Rig rig;
  WalkthroughOutput out;
  const Vec3 start = rig.truth->kinematics().fk(rig.q).position;
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(usable(rig.step({0, 4, 0}, out)));
  const Vec3 moved = rig.truth->kinematics().fk(rig.q).position - start;
  // 4 N (3 N past the 1 N dead-band) on M = 1 kg, D = 4 N s/m for 0.5 s: 0.75 (0.5 - 0.25 (1 - e^-2)) = 0.21 m.
  // Measured 0.10 mm off (the 1 ms steps against the closed form), and 1.9e-8 m across the
  // force (the rig's tool model is the controller's, so nothing leaks into x or z).
  EXPECT_NEAR(moved.y(), 0.75 * (0.5 - 0.25 * (1 - std::exp(-2.0))), 5e-4);
  EXPECT_LT(std::abs(moved.x()) + std::abs(moved.z()), 1e-6);
  EXPECT_TRUE(out.guiding);
}

TEST(Walkthrough, ReleasedEnablingHoldsWithoutFault) {
  Rig rig;
  WalkthroughOutput out;
  for (int k = 0; k < 200; ++k) EXPECT_EQ(rig.step({0, 20, 0}, out, false), Status::ok);
  EXPECT_FALSE(out.guiding);
  EXPECT_EQ(out.q_command, rig.robot.home);
  EXPECT_EQ(out.trip, InterlockTrip::enabling_released);
}

TEST(Walkthrough, FaultsHoldPositionLogTheEventAndKeepTheRecording) {
  Rig rig;
  WalkthroughOutput out;
  motion::TaughtPath path(rig.robot.dof());
  path.reserve(2000);
  double t = 0;
  auto record = [&](Status s) {
    t += 0.001;
    if (usable(s)) path.append({t, rig.truth->kinematics().fk(rig.q), rig.q, false});
  };
  for (int k = 0; k < 300; ++k) record(rig.step({0, 10, 0}, out));
  const std::size_t recorded = path.size();
  const JointVec held = rig.q;

  // Each bad input is a good one (the rig's estimator keeps following the held robot) spoiled.
  auto expect_fault = [&](auto spoil, WalkthroughEvent e) {
    WalkthroughInput in{rig.q, rig.load(rig.q, {0, 10, 0}, true), true, true, 0.001};
    spoil(in);
    const std::size_t before = rig.wt->event_count();
    const Status s = rig.wt->update(in, out);
    record(s);
    EXPECT_EQ(s, Status::fault) << to_string(e);
    EXPECT_EQ(out.q_command, held) << to_string(e);
    ASSERT_EQ(rig.wt->event_count(), before + 1);
    EXPECT_EQ(rig.wt->event(before).event, e);
  };
  expect_fault([](WalkthroughInput& in) { in.ft.force.x() = std::numeric_limits<double>::quiet_NaN(); },
               WalkthroughEvent::bad_wrench);
  expect_fault([](WalkthroughInput& in) { in.ft.force.z() = 5000; }, WalkthroughEvent::saturated_wrench);
  expect_fault([](WalkthroughInput& in) { in.ft_valid = false; }, WalkthroughEvent::lost_packet);
  // 0.5 rad in 1 ms: the measured pose jumps.
  expect_fault([](WalkthroughInput& in) { in.q[0] += 0.5; }, WalkthroughEvent::pose_jump);
  expect_fault([](WalkthroughInput& in) { in.q[2] = std::numeric_limits<double>::infinity(); },
               WalkthroughEvent::bad_joint_state);
  EXPECT_EQ(path.size(), recorded) << "nothing recorded during faults, nothing lost";
  // Good data again: guiding resumes from the held set-point.
  for (int k = 0; k < 50; ++k) record(rig.step({0, 10, 0}, out));
  EXPECT_TRUE(usable(out.status)) << to_string(out.status) << ", last event "
                                  << to_string(rig.wt->event(rig.wt->stored_events() - 1).event)
                                  << ", events " << rig.wt->event_count() << ", trip " << to_string(out.trip);
  EXPECT_GT(path.size(), recorded);
}

TEST(Walkthrough, MaxForceInterlockLatchesUntilCleared) {
  Rig rig;
  WalkthroughOutput out;
  EXPECT_EQ(rig.step({0, 400, 0}, out), Status::fault);
  EXPECT_EQ(out.trip, InterlockTrip::max_force);
  EXPECT_EQ(rig.step({0, 0, 0}, out), Status::fault);
  rig.wt->clear_fault();
  EXPECT_TRUE(usable(rig.step({0, 0, 0}, out)));
}

TEST(Walkthrough, CycleDoesNotAllocate) {
  Rig rig;
  WalkthroughOutput out;
  for (int k = 0; k < 10; ++k) rig.step({0, 10, 0}, out);
  const Wrench w = rig.load(rig.q, {0, 10, 0});
  MallocGuard guard;
  for (int k = 0; k < 200; ++k) {
    WalkthroughInput in{rig.q, w, true, true, 0.001};
    rig.wt->update(in, out);
    rig.q = out.q_command;
  }
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
}  // namespace tandem::interaction

namespace tandem::interaction {
namespace {

TEST(Walkthrough, BadPeriodHoldsAndResumesFromRest) {
  Rig rig;
  WalkthroughOutput out;
  for (int k = 0; k < 200; ++k) rig.step({0, 10, 0}, out);  // moving
  const JointVec held = rig.q;
  // (The rig's own estimator is not advanced: the controller rejects this period.)
  WalkthroughInput in{rig.q, rig.load(rig.q, {0, 10, 0}, false), true, true, 1e-320};
  EXPECT_EQ(rig.wt->update(in, out), Status::invalid_input);
  EXPECT_EQ(out.q_command, held);
  EXPECT_EQ(rig.wt->event(rig.wt->stored_events() - 1).event, WalkthroughEvent::bad_period);
  EXPECT_TRUE(out.admittance.velocity.allFinite());
  // Released enabling, then pressed again with no force: the robot stays where it was held.
  for (int k = 0; k < 50; ++k) rig.step({0, 0, 0}, out, false);
  for (int k = 0; k < 50; ++k) rig.step({0, 0, 0}, out, true);
  EXPECT_LT((rig.q - held).norm(), 1e-9) << "no lurch from the velocity before the hold";
}

}  // namespace
}  // namespace tandem::interaction
