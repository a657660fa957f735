// Liveliness: a publishing process killed with SIGKILL (no goodbye on the wire) is noticed by
// the subscriber's mailbox when the writer's lease runs out. The base of "the control node
// treats the person as unknown when the tracking node dies" (issue 20, not built yet).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "tandem/runtime/dds_cell_publisher.hpp"
#include "tandem/runtime/dds_mailbox.hpp"
#include "tandem/runtime/test/dds_test_support.hpp"

namespace tandem::runtime {
namespace dds_liveliness_test {

constexpr double kLease = 0.3;  // s, offered by the writer

[[noreturn]] void publish_forever() {
  const DdsParticipant participant(dds_test::loopback(125));
  CellStatePublisherParams p;
  p.joint_names = {"a", "b"};
  p.qos.lease = kLease;
  CellStatePublisher pub(participant, p);
  CellState s;
  s.q = JointVec::Zero(2);
  s.qd = JointVec::Zero(2);
  for (int k = 0;; ++k) {
    s.time = 0.01 * k;
    pub.push(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

TEST(DdsLiveliness, AKilledPublisherIsNoticedWithinItsLease) {
  // Fork before this process touches Cyclone: the child is a clean publishing process.
  const pid_t child = fork();
  if (child == 0) publish_forever();
  const DdsParticipant participant(dds_test::loopback(125));
  JointStateMailbox joints(participant, sensor_msgs_msg_dds__JointState__desc, "rt/joint_states");
  const bool alive = dds_test::wait_until(
      [&] { return joints.writers_alive() == 1 && joints.accepted() > 0; }, 10.0);
  if (!alive) kill(child, SIGKILL);
  ASSERT_TRUE(alive);
  kill(child, SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  waitpid(child, nullptr, 0);
  ASSERT_TRUE(dds_test::wait_until([&] { return joints.writers_alive() == 0; }, 5.0));
  const double noticed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  // The lease, plus Cyclone's lease-check granularity and this loop's 10 ms; not before most of
  // the lease has run (it is the lease that tells, the dead process sends nothing).
  EXPECT_LE(noticed, kLease + 0.2);
  EXPECT_GE(noticed, 0.5 * kLease);
  RecordProperty("noticed_s", std::to_string(noticed));
  EXPECT_EQ(joints.reader().liveliness_lost(), 1u);
}

}  // namespace dds_liveliness_test
}  // namespace tandem::runtime
