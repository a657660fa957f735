// The cell's state from the RT side's push() through the publisher thread and Cyclone
// (loopback configuration) into subscription mailboxes, in one process; malformed samples
// dropped and counted by the subscriber side; push() allocation-free.
#include "tandem/runtime/dds_cell_publisher.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/runtime/dds_mailbox.hpp"
#include "tandem/runtime/test/dds_test_support.hpp"

namespace tandem::runtime {
namespace dds_cell_publisher_test {

CellState state(double t) {
  CellState s;
  s.time = t;
  s.q = (JointVec(6) << 0.1, -1.2, 1.3, -0.4, 0.5 + t, -0.6).finished();
  s.qd = (JointVec(6) << 0.01, 0.02, 0.03, 0.04, 0.05, 0.06).finished();
  s.ft = {Vec3(1.5, -2.5, 9.81), Vec3(0.1, 0.2, -0.3)};
  s.ft_valid = true;
  s.tcp = {Vec3(0.5, 0.1, 0.4), Quat(Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized()))};
  s.has_tcp = true;
  return s;
}

CellStatePublisherParams ur_params() {
  CellStatePublisherParams p;
  p.joint_names = {"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"};
  return p;
}

TEST(DdsCellPublisher, PushedStatesArriveInTheMailboxesWithTheirValues) {
  const DdsParticipant pub_side(dds_test::loopback(121));
  const DdsParticipant sub_side(dds_test::loopback(121));
  JointStateMailbox joints(sub_side, sensor_msgs_msg_dds__JointState__desc, "rt/joint_states");
  WrenchMailbox wrench(sub_side, geometry_msgs_msg_dds__WrenchStamped__desc, "rt/ft_sensor/wrench");
  PoseMailbox pose(sub_side, geometry_msgs_msg_dds__PoseStamped__desc, "rt/tcp_pose");
  CellStatePublisher pub(pub_side, ur_params());
  ASSERT_TRUE(dds_test::wait_until([&] { return pub.joint_states().matched() > 0; }, 5.0));
  // Best effort: push until the three mailboxes have had one (discovery of the other two
  // topics may finish a little later).
  double t = 0.0;
  ASSERT_TRUE(dds_test::wait_until(
      [&] { return joints.accepted() > 0 && wrench.accepted() > 0 && pose.accepted() > 0; }, 5.0,
      [&] { pub.push(state(t += 0.001)); }));
  pub.stop();
  EXPECT_EQ(pub.published(), pub.pushed() - pub.dropped());
  EXPECT_EQ(pub.write_errors(), 0u);

  JointStateSample js;
  ASSERT_TRUE(joints.read(js));
  const CellState sent = state(js.stamp);  // the state of that stamp: t is exact in ns here
  EXPECT_EQ(js.position.size(), 6);
  EXPECT_EQ(js.velocity.size(), 6);
  EXPECT_EQ(js.effort.size(), 0);  // no joint torques: sent empty, as ROS 2 allows
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(js.position[i], sent.q[i], 1e-9) << i;  // stamp rounded to 1 ns
    EXPECT_EQ(js.velocity[i], sent.qd[i]) << i;
  }
  WrenchSample w;
  ASSERT_TRUE(wrench.read(w));
  EXPECT_EQ(w.wrench.force, sent.ft.force);
  EXPECT_EQ(w.wrench.torque, sent.ft.torque);
  PoseSample p;
  ASSERT_TRUE(pose.read(p));
  EXPECT_EQ(p.pose.position, sent.tcp.position);
  EXPECT_NEAR(p.pose.orientation.angularDistance(sent.tcp.orientation), 0.0, 1e-12);
  EXPECT_EQ(joints.malformed(), 0u);
}

TEST(DdsCellPublisher, MalformedJointStatesAreDroppedAndCounted) {
  const DdsParticipant participant(dds_test::loopback(122));
  DdsQosSpec reliable = DdsQosSpec::state();
  reliable.reliability = DdsReliability::reliable;
  reliable.depth = 16;
  JointStateMailbox joints(participant, sensor_msgs_msg_dds__JointState__desc, "rt/joint_states",
                           reliable);
  DdsWriter writer(participant, sensor_msgs_msg_dds__JointState__desc, "rt/joint_states", reliable);
  ASSERT_TRUE(dds_test::wait_until([&] { return writer.matched() > 0; }, 5.0));

  char a[] = "a", b[] = "b";
  std::vector<char*> names = {a, b};
  std::vector<double> pos = {0.1, 0.2}, one = {0.3},
                      nan = {0.1, std::numeric_limits<double>::quiet_NaN()};
  const auto msg = [&](std::vector<double>& p, std::vector<double>& v) {
    sensor_msgs_msg_dds__JointState_ w{};
    w.name = {2, 2, names.data(), false};
    w.position = {static_cast<std::uint32_t>(p.size()), static_cast<std::uint32_t>(p.size()),
                  p.data(), false};
    w.velocity = {static_cast<std::uint32_t>(v.size()), static_cast<std::uint32_t>(v.size()),
                  v.data(), false};
    return w;
  };
  const auto good = msg(pos, pos), short_velocity = msg(pos, one), with_nan = msg(nan, pos),
             short_position = msg(one, pos);
  ASSERT_TRUE(writer.write(&short_velocity));
  ASSERT_TRUE(writer.write(&with_nan));
  ASSERT_TRUE(writer.write(&short_position));
  ASSERT_TRUE(writer.write(&good));
  ASSERT_TRUE(dds_test::wait_until([&] { return joints.received() >= 4; }, 5.0));
  EXPECT_EQ(joints.malformed(), 3u);
  EXPECT_EQ(joints.accepted(), 1u);
  EXPECT_EQ(joints.last_problem(), WireCheck::wrong_sizes);
  JointStateSample js;
  ASSERT_TRUE(joints.read(js));
  EXPECT_EQ(js.position[1], 0.2);  // the good one, never a malformed one
}

TEST(DdsCellPublisher, PushAllocatesNothingAndAFullQueueDropsAndCounts) {
  const DdsParticipant participant(dds_test::loopback(123));
  CellStatePublisherParams p = ur_params();
  p.queue = 4;
  CellStatePublisher pub(participant, p);
  const CellState s = state(1.0);
  long allocations = 0;
  {
    MallocGuard guard;
    for (int i = 0; i < 2000; ++i) pub.push(s);
    allocations = guard.count();
  }
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  EXPECT_EQ(allocations, 0);
  pub.stop();
  EXPECT_EQ(pub.pushed(), 2000u);
  EXPECT_EQ(pub.published() + pub.dropped(), 2000u);
  // 2000 pushes take well under a millisecond, one publication about 10 us: most find it full.
  EXPECT_GT(pub.dropped(), 0u);
}

}  // namespace dds_cell_publisher_test
}  // namespace tandem::runtime
