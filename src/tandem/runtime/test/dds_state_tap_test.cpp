// The tap at the end of the 1 kHz pipeline: the asked rate as a whole number of periods, the
// measurement and the TCP pose of the measured q (the kinematics') on the wire.
#include "tandem/runtime/dds_state_tap.hpp"

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/model/robot_description.hpp"
#include "tandem/runtime/dds_mailbox.hpp"
#include "tandem/runtime/test/dds_test_support.hpp"

namespace tandem::runtime {
namespace dds_state_tap_test {

TEST(DdsStateTap, PublishesAtTheAskedRateWithTheTcpPoseOfTheMeasuredJoints) {
  const model::RobotDescription robot = model::load_robot(model::find_robot_file("ur5"));
  const model::Kinematics kin(robot);
  const DdsParticipant participant(dds_test::loopback(124));
  PoseMailbox pose(participant, geometry_msgs_msg_dds__PoseStamped__desc, "rt/tcp_pose");
  CellStatePublisherParams pp;
  for (const auto& j : robot.joints) pp.joint_names.push_back(j.name);
  CellStatePublisher pub(participant, pp);
  ASSERT_TRUE(dds_test::wait_until([&] { return pose.reader().matched() > 0; }, 5.0));
  DdsStateTap tap(pub, 100.0, &kin);  // 100 Hz of a 1 kHz loop: every 10th period

  DriverMeasurement m;
  m.q = robot.home;
  m.q[0] += 0.3;
  m.qd = JointVec::Zero(robot.dof());
  Cycle c;
  c.period = 0.001;
  c.measurement = &m;
  for (int i = 0; i < 100; ++i) {
    c.index = i;
    c.time = 0.001 * i;
    tap.update(c);
  }
  EXPECT_EQ(tap.pushes(), 10u);  // periods 0, 10, ..., 90
  PoseSample got;
  ASSERT_TRUE(dds_test::wait_until([&] { return pose.read(got); }, 5.0));
  const Pose expected = kin.fk(m.q);
  EXPECT_NEAR((got.pose.position - expected.position).norm(), 0.0, 1e-12);
  EXPECT_NEAR(got.pose.orientation.angularDistance(expected.orientation), 0.0, 1e-9);
  EXPECT_THROW(DdsStateTap(pub, -1.0), ConfigError);
}

}  // namespace dds_state_tap_test
}  // namespace tandem::runtime
