// The wire: type names as ROS 2 names them, Cyclone's XCDR1 bytes of a JointState against bytes
// worked out by hand from the CDR rules, and the checks of decode().
#include "tandem/runtime/dds_wire.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rosgraph_msgs.h"
#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem/runtime/test/dds_test_support.hpp"

namespace tandem::runtime {
namespace dds_wire_test {

TEST(DdsWire, TypeNamesAreTheRos2RmwNames) {
  EXPECT_STREQ(sensor_msgs_msg_dds__JointState__desc.m_typename,
               "sensor_msgs::msg::dds_::JointState_");
  EXPECT_STREQ(geometry_msgs_msg_dds__WrenchStamped__desc.m_typename,
               "geometry_msgs::msg::dds_::WrenchStamped_");
  EXPECT_STREQ(geometry_msgs_msg_dds__PoseStamped__desc.m_typename,
               "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_STREQ(geometry_msgs_msg_dds__TwistStamped__desc.m_typename,
               "geometry_msgs::msg::dds_::TwistStamped_");
  EXPECT_STREQ(rosgraph_msgs_msg_dds__Clock__desc.m_typename, "rosgraph_msgs::msg::dds_::Clock_");
  EXPECT_STREQ(tandem_msgs_msg_dds__SkeletonFused__desc.m_typename,
               "tandem_msgs::msg::dds_::SkeletonFused_");
  EXPECT_STREQ(tandem_msgs_msg_dds__BodyCapsules__desc.m_typename,
               "tandem_msgs::msg::dds_::BodyCapsules_");
  EXPECT_STREQ(tandem_msgs_msg_dds__SimTick__desc.m_typename, "tandem_msgs::msg::dds_::SimTick_");
  // No key: ROS 2 topics are keyless (one instance).
  EXPECT_EQ(sensor_msgs_msg_dds__JointState__desc.m_nkeys, 0u);
}

TEST(DdsWire, RosTimeSplitsSecondsAndRoundsNanoseconds) {
  const auto t = to_ros_time(12.25);
  EXPECT_EQ(t.sec, 12);
  EXPECT_EQ(t.nanosec, 250'000'000u);
  const auto up = to_ros_time(2.9999999999);  // rounds into the next second, not to 1e9 ns
  EXPECT_EQ(up.sec, 3);
  EXPECT_EQ(up.nanosec, 0u);
  EXPECT_EQ(to_ros_time(std::numeric_limits<double>::quiet_NaN()).sec, 0);
  EXPECT_EQ(to_ros_time(-1.0).nanosec, 0u);
  EXPECT_DOUBLE_EQ(from_ros_time({7, 125'000'000u}), 7.125);
}

// The serialised bytes of one JointState as Cyclone writes them, taken back with dds_takecdr.
std::vector<std::uint8_t> cyclone_bytes(const sensor_msgs_msg_dds__JointState_& msg, int domain) {
  const DdsParticipant participant(dds_test::loopback(domain));
  DdsQosSpec q = DdsQosSpec::state();
  q.reliability = DdsReliability::reliable;  // local delivery, no loss
  DdsWriter writer(participant, sensor_msgs_msg_dds__JointState__desc, "rt/golden", q);
  const DdsReader reader(participant, sensor_msgs_msg_dds__JointState__desc, "rt/golden", q);
  std::vector<std::uint8_t> bytes;
  dds_test::wait_until([&] { return writer.matched() > 0; }, 5.0);
  EXPECT_TRUE(writer.write(&msg));
  dds_test::wait_until(
      [&] {
        ddsi_serdata* d = nullptr;
        dds_sample_info_t info;
        if (dds_takecdr(reader.handle(), &d, 1, &info, DDS_ANY_STATE) != 1) return false;
        bytes.resize(ddsi_serdata_size(d));
        ddsi_serdata_to_ser(d, 0, bytes.size(), bytes.data());
        ddsi_serdata_unref(d);
        return true;
      },
      5.0);
  return bytes;
}

TEST(DdsWire, JointStateBytesAreXcdr1AsWorkedOutByHand) {
  JointStateEncoder enc({"j1", "j2"}, "base");
  JointStateSample s;
  s.stamp = 1.5;
  s.position = (JointVec(2) << 1.0, -0.5).finished();
  s.velocity = (JointVec(2) << 0.25, 2.0).finished();
  const auto bytes = cyclone_bytes(enc.encode(s), 120);
  // Offsets are those of the payload (alignment counts from after the 4-byte header).
  const std::vector<std::uint8_t> expected = {
      0x00, 0x01, 0x00, 0x00,        // encapsulation: CDR_LE (XCDR1, little-endian), options 0
      0x01, 0x00, 0x00, 0x00,        //  0: stamp.sec = 1 (int32)
      0x00, 0x65, 0xcd, 0x1d,        //  4: stamp.nanosec = 500000000 = 0x1dcd6500
      0x05, 0x00, 0x00, 0x00,        //  8: frame_id length 5 ("base" and its NUL)
      'b',  'a',  's',  'e',  0x00,  // 12..16
      0x00, 0x00, 0x00,              // 17: pad to 4
      0x02, 0x00, 0x00, 0x00,        // 20: name: 2 strings
      0x03, 0x00, 0x00, 0x00, 'j',  '1',  0x00,        // 24: "j1" (3 with NUL)
      0x00,                                            // 31: pad to 4
      0x03, 0x00, 0x00, 0x00, 'j',  '2',  0x00,        // 32: "j2"
      0x00,                                            // 39: pad to 4
      0x02, 0x00, 0x00, 0x00,                          // 40: position: 2 doubles
      0x00, 0x00, 0x00, 0x00,                          // 44: pad to 8
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf0, 0x3f,  // 48: 1.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xe0, 0xbf,  // 56: -0.5
      0x02, 0x00, 0x00, 0x00,                          // 64: velocity: 2 doubles
      0x00, 0x00, 0x00, 0x00,                          // 68: pad to 8
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xd0, 0x3f,  // 72: 0.25
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40,  // 80: 2.0
      0x00, 0x00, 0x00, 0x00,  // 88: effort: empty (no padding for no elements)
  };
  EXPECT_EQ(bytes, expected);
}

sensor_msgs_msg_dds__JointState_ joint_state(std::vector<double>& pos, std::vector<double>& vel,
                                             std::vector<char*>& names) {
  sensor_msgs_msg_dds__JointState_ w{};
  w.header.stamp = {3, 5u};
  w.name = {static_cast<std::uint32_t>(names.size()), static_cast<std::uint32_t>(names.size()),
            names.data(), false};
  w.position = {static_cast<std::uint32_t>(pos.size()), static_cast<std::uint32_t>(pos.size()),
                pos.data(), false};
  w.velocity = {static_cast<std::uint32_t>(vel.size()), static_cast<std::uint32_t>(vel.size()),
                vel.data(), false};
  return w;
}

TEST(DdsWire, DecodeRefusesSizesThatDisagreeNanAndBadStamps) {
  char a[] = "a", b[] = "b";
  std::vector<char*> names = {a, b};
  std::vector<double> pos = {0.1, 0.2}, vel = {1.0, 2.0};
  JointStateSample out;
  auto w = joint_state(pos, vel, names);
  ASSERT_EQ(decode(w, out), WireCheck::ok);
  EXPECT_DOUBLE_EQ(out.stamp, 3.000000005);
  EXPECT_EQ(out.position.size(), 2);
  EXPECT_EQ(out.position[1], 0.2);
  EXPECT_EQ(out.velocity[0], 1.0);
  EXPECT_EQ(out.effort.size(), 0);

  std::vector<double> short_vel = {1.0};
  auto w2 = joint_state(pos, short_vel, names);
  EXPECT_EQ(decode(w2, out), WireCheck::wrong_sizes);
  std::vector<char*> one_name = {a};
  auto w3 = joint_state(pos, vel, one_name);
  EXPECT_EQ(decode(w3, out), WireCheck::wrong_sizes);
  std::vector<double> nan_pos = {0.1, std::numeric_limits<double>::quiet_NaN()};
  auto w4 = joint_state(nan_pos, vel, names);
  EXPECT_EQ(decode(w4, out), WireCheck::not_finite);
  auto w5 = joint_state(pos, vel, names);
  w5.header.stamp.nanosec = 1'000'000'000u;
  EXPECT_EQ(decode(w5, out), WireCheck::bad_stamp);
  std::vector<double> many(kMaxJoints + 1, 0.0);
  std::vector<char*> no_names;
  std::vector<double> no_vel;
  auto w6 = joint_state(many, no_vel, no_names);
  EXPECT_EQ(decode(w6, out), WireCheck::too_many_joints);
  // A refused sample leaves the output as the last good one.
  EXPECT_EQ(out.position[1], 0.2);
}

TEST(DdsWire, WrenchAndPoseRoundTripAndRefuseBadValues) {
  WrenchSample w{2.5, {Vec3(1, 2, 3), Vec3(-0.1, 0.2, -0.3)}};
  const std::string frame = "ft_sensor";
  auto wire = encode(w, frame);
  EXPECT_STREQ(wire.header.frame_id, "ft_sensor");
  WrenchSample back;
  ASSERT_EQ(decode(wire, back), WireCheck::ok);
  EXPECT_EQ(back.wrench.force, w.wrench.force);
  EXPECT_EQ(back.wrench.torque, w.wrench.torque);
  EXPECT_DOUBLE_EQ(back.stamp, 2.5);
  wire.wrench.torque.y = std::numeric_limits<double>::infinity();
  EXPECT_EQ(decode(wire, back), WireCheck::not_finite);

  PoseSample p{1.0, {Vec3(0.4, 0.1, 0.6), Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()))}};
  auto pw = encode(p, frame);
  PoseSample pb;
  ASSERT_EQ(decode(pw, pb), WireCheck::ok);
  EXPECT_NEAR(pb.pose.orientation.angularDistance(p.pose.orientation), 0.0, 1e-12);
  pw.pose.orientation.w *= 2.0;  // not a unit quaternion
  EXPECT_EQ(decode(pw, pb), WireCheck::bad_quaternion);
}

// The capsules cross as the doubles they are (the lock-step run's equality rests on it), and
// a capsule the barrier would use is refused when it is not finite.
TEST(DdsWire, BodyCapsulesRoundTripExactlyAndRefuseBadValues) {
  BodyCapsulesSample in;
  in.stamp = 2.5;
  for (int i = 0; i < model::kBodyParts; ++i) {
    model::BodyCapsule& p = in.body.parts[static_cast<std::size_t>(i)];
    const double k = 0.1 * (i + 1) / 3.0;  // not a short binary fraction
    p.capsule = {Vec3(k, -k, 1.0 / 7.0), Vec3(2 * k, k / 3.0, 0.3), 0.05 + k / 11.0};
    p.velocity_a = {k, 0.2, -0.3};
    p.velocity_b = {-k, 1.0 / 3.0, 0.0};
    p.acceleration_a = {0.0, k * k, 1e-9};
    p.acceleration_b = {std::sqrt(2.0), 0.0, -k};
    p.usable = i != 3;
    p.age = i == 5 ? std::numeric_limits<double>::infinity() : k / 9.0;
    p.radius_rate = i == 7 ? 1.6 : 0.0;
    p.radius_acceleration = i == 7 ? 0.25 : 0.0;
    p.guarded = i == 7;
  }
  in.body.parts[3].capsule.a = {NAN, NAN, NAN};  // an unusable part may hold anything
  in.known = true;
  in.guarded_parts = 1;
  in.max_growth = 0.0123456789;
  in.guard_tripped = false;
  const std::string frame = "base_link";
  const tandem_msgs_msg_dds__BodyCapsules_ w = encode(in, frame);
  BodyCapsulesSample out;
  ASSERT_EQ(decode(w, out), WireCheck::ok);
  EXPECT_EQ(out.stamp, 2.5);
  for (std::size_t i = 0; i < in.body.parts.size(); ++i) {
    const model::BodyCapsule &a = in.body.parts[i], &b = out.body.parts[i];
    if (i != 3) {
      EXPECT_EQ(a.capsule.a, b.capsule.a) << i;
    }
    EXPECT_EQ(a.capsule.b, b.capsule.b) << i;
    EXPECT_EQ(a.capsule.radius, b.capsule.radius) << i;
    EXPECT_EQ(a.velocity_a, b.velocity_a) << i;
    EXPECT_EQ(a.velocity_b, b.velocity_b) << i;
    EXPECT_EQ(a.acceleration_a, b.acceleration_a) << i;
    EXPECT_EQ(a.acceleration_b, b.acceleration_b) << i;
    EXPECT_EQ(a.usable, b.usable) << i;
    EXPECT_EQ(a.age, b.age) << i;
    EXPECT_EQ(a.radius_rate, b.radius_rate) << i;
    EXPECT_EQ(a.radius_acceleration, b.radius_acceleration) << i;
    EXPECT_EQ(a.guarded, b.guarded) << i;
  }
  EXPECT_TRUE(out.known);
  EXPECT_EQ(out.guarded_parts, 1);
  EXPECT_EQ(out.max_growth, 0.0123456789);

  tandem_msgs_msg_dds__BodyCapsules_ bad = w;
  bad.velocity_b[0].y = NAN;  // a usable part's motion
  EXPECT_EQ(decode(bad, out), WireCheck::not_finite);
  bad = w;
  bad.radius[1] = -0.01;
  EXPECT_EQ(decode(bad, out), WireCheck::not_finite);
  bad = w;
  bad.age[2] = NAN;
  EXPECT_EQ(decode(bad, out), WireCheck::not_finite);
  bad = w;
  bad.guarded_parts = model::kBodyParts + 1;
  EXPECT_EQ(decode(bad, out), WireCheck::wrong_sizes);
  bad = w;
  bad.header.stamp.nanosec = 1'000'000'000u;
  EXPECT_EQ(decode(bad, out), WireCheck::bad_stamp);
}

TEST(DdsWire, SimTickCarriesTheCellTimeItselfAndMustAgreeWithItsClock) {
  SimTickSample in;
  in.time = 1.0 + 1e-10;  // below the ns stamp: it alone would give 1.0
  in.index = 300;
  in.run = 2;
  in.seed = 7;
  in.true_radii = true;
  const tandem_msgs_msg_dds__SimTick_ w = encode(in);
  EXPECT_NE(from_ros_time(w.clock), in.time);
  SimTickSample out;
  ASSERT_EQ(decode(w, out), WireCheck::ok);
  EXPECT_EQ(out.time, in.time);
  EXPECT_EQ(out.index, 300);
  EXPECT_EQ(out.run, 2u);
  EXPECT_EQ(out.seed, 7);
  EXPECT_TRUE(out.true_radii);
  EXPECT_FALSE(out.end);
  tandem_msgs_msg_dds__SimTick_ bad = w;
  bad.time += 1e-5;  // clock and time disagree
  EXPECT_EQ(decode(bad, out), WireCheck::bad_stamp);
  bad = w;
  bad.time = NAN;
  EXPECT_EQ(decode(bad, out), WireCheck::not_finite);
}

}  // namespace dds_wire_test
}  // namespace tandem::runtime
