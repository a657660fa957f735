#include "tandem/interaction/coaching_controller.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/model/data_paths.hpp"

namespace tandem::interaction {
namespace {

/// A KUKA LWR 4+ (the thesis's ch. 4 robot) with the laser-pointer handle fed the wrench its
/// tool puts on the sensor (gravity and inertia from a second estimator following the same
/// joints) plus a hand force: the cycle runs without the simulator (the measured joints are
/// the commanded ones).
struct Rig {
  model::RobotDescription robot = model::load_robot(model::find_robot_file("kuka_lwr4"));
  model::ToolDescription tool = model::load_tool(model::find_tool_file("laser_pointer"));
  CoachingControllerParams params;
  std::unique_ptr<CoachingController> cc;
  std::unique_ptr<ContactSensing> truth;
  JointVec q;
  Pose start;
  Rig() {
    params.coaching.admittance.axes_enabled << 1, 1, 1, 0, 0, 0;
    cc = std::make_unique<CoachingController>(robot, tool, params);
    truth = std::make_unique<ContactSensing>(robot, tool, params.sensing);
    q = robot.home;
    truth->reset(q);
    start = truth->kinematics().fk(q);
    cc->reset(q, load(q, Vec3::Zero(), false));
  }
  Wrench load(const JointVec& qq, const Vec3& F_W, bool moving) {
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
  /// The reference: 0.15 m along world y in 3 s (minimum jerk), orientation fixed.
  CoachingReference reference(double t) const {
    const double s = std::clamp(t / 3.0, 0.0, 1.0);
    const double p = s * s * s * (10 - 15 * s + 6 * s * s);
    const double dp = t < 3.0 ? (30 * s * s - 60 * s * s * s + 30 * s * s * s * s) / 3.0 : 0.0;
    CoachingReference r;
    r.pose = {start.position + Vec3(0, 0.15 * p, 0), start.orientation};
    r.velocity[1] = 0.15 * dp;
    return r;
  }
  Status step(double t, const Vec3& F_W, CoachingOutput& out, bool on_path = false, bool enabling = true) {
    CoachingInput in{q, load(q, F_W, true), true, reference(t), on_path, 0.001, enabling};
    const Status s = cc->update(in, out);
    q = out.q_command;
    return s;
  }
};

TEST(CoachingController, TracksTheReferenceThenYieldsToTheHand) {
  Rig rig;
  CoachingOutput out;
  double max_err = 0;
  for (int k = 1; k <= 1500; ++k) {
    ASSERT_TRUE(usable(rig.step(k * 0.001, Vec3::Zero(), out)));
    const Pose X = rig.truth->kinematics().fk(rig.q);
    max_err = std::max(max_err, (X.position - rig.reference(k * 0.001).pose.position).norm());
    ASSERT_EQ(out.coaching.phase, CoachingPhase::tracking) << k;
  }
  EXPECT_LT(max_err, 5e-4);  // tool compensation residual and the 1 N dead-band: no motion
  // The operator grasps and pushes 10 N along world z: correcting, compliant, and the robot
  // moves up (it was stiff at 200 N/m: 10 N would be 5 cm of spring deflection at most).
  const double z0 = rig.truth->kinematics().fk(rig.q).position.z();
  int k = 1500;
  for (; k < 1800; ++k) ASSERT_TRUE(usable(rig.step(k * 0.001, {0, 0, 10}, out)));
  EXPECT_EQ(out.coaching.phase, CoachingPhase::correcting);
  EXPECT_EQ(out.coaching.stiffness, rig.params.coaching.stiffness.compliant);
  EXPECT_GT(rig.truth->kinematics().fk(rig.q).position.z() - z0, 0.06);
  // Hands off: released 0.25 s later, then rejoining with the stiffness coming back.
  int released_at = -1;
  for (; k < 2200; ++k) {
    rig.step(k * 0.001, Vec3::Zero(), out);
    if (out.coaching.events.released) released_at = k;
  }
  EXPECT_GT(released_at, 1800 + 240);
  EXPECT_LT(released_at, 1800 + 300);
  EXPECT_EQ(out.coaching.phase, CoachingPhase::rejoining);
  EXPECT_GT(out.coaching.tank.stiffness[0], 0.0);
  EXPECT_EQ(rig.cc->event_count(), 0u) << to_string(rig.cc->event(0).event) << " at " << rig.cc->event(0).time;
}

// Coaching is hand guiding: without the enabling switch the same 10 N push moves nothing; pressed,
// it corrects; let go of the switch while still pushing, the correction ends as a release.
TEST(CoachingController, WithoutTheEnablingSwitchTheHandMovesNothing) {
  Rig rig;
  CoachingOutput out;
  for (int k = 1; k <= 1500; ++k) ASSERT_TRUE(usable(rig.step(k * 0.001, Vec3::Zero(), out)));
  const double z0 = rig.truth->kinematics().fk(rig.q).position.z();
  int k = 1500;
  for (; k < 1800; ++k) ASSERT_TRUE(usable(rig.step(k * 0.001, {0, 0, 10}, out, false, false)));
  EXPECT_EQ(out.coaching.phase, CoachingPhase::tracking);
  // Measured 3.7e-10 m: the robot holds its commanded pose exactly.
  EXPECT_LT(std::abs(rig.truth->kinematics().fk(rig.q).position.z() - z0), 1e-6);
  for (; k < 2100; ++k) ASSERT_TRUE(usable(rig.step(k * 0.001, {0, 0, 10}, out)));
  EXPECT_EQ(out.coaching.phase, CoachingPhase::correcting);
  EXPECT_GT(rig.truth->kinematics().fk(rig.q).position.z() - z0, 0.06);
  int released_at = -1;
  for (; k < 2500; ++k) {
    rig.step(k * 0.001, {0, 0, 10}, out, false, false);
    if (out.coaching.events.released) released_at = k;
  }
  EXPECT_GT(released_at, 2100);
  EXPECT_LT(released_at, 2100 + 300);
  EXPECT_EQ(out.coaching.phase, CoachingPhase::rejoining);
}

TEST(CoachingController, FaultsHoldAndTheCycleDoesNotAllocate) {
  Rig rig;
  CoachingOutput out;
  MallocGuard guard;
  for (int k = 1; k <= 300; ++k) rig.step(k * 0.001, k > 100 ? Vec3(0, 0, 9) : Vec3::Zero(), out);
  const JointVec held = out.q_command;
  CoachingInput in{rig.q, rig.load(rig.q, Vec3::Zero(), false), true, rig.reference(0.3), false, 0.001};
  in.ft.force.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rig.cc->update(in, out), Status::fault);
  EXPECT_EQ(out.q_command, held);
  in = {rig.q, rig.load(rig.q, Vec3::Zero(), false), false, rig.reference(0.3), false, 0.001};
  EXPECT_EQ(rig.cc->update(in, out), Status::fault);  // lost packet
  in.ft_valid = true;
  in.reference.pose.position.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rig.cc->update(in, out), Status::invalid_input);
  EXPECT_EQ(out.q_command, held);
  in.reference = rig.reference(0.3);
  in.dt = 5.0;
  EXPECT_EQ(rig.cc->update(in, out), Status::invalid_input);
  EXPECT_EQ(guard.count(), 0);
  EXPECT_EQ(rig.cc->event_count(), 3u);
  EXPECT_EQ(rig.cc->event(0).event, WalkthroughEvent::bad_wrench);
  EXPECT_EQ(rig.cc->event(1).event, WalkthroughEvent::lost_packet);
  EXPECT_EQ(rig.cc->event(2).event, WalkthroughEvent::bad_period);
}

}  // namespace
}  // namespace tandem::interaction
