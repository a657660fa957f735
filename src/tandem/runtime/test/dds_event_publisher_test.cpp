// The cell's task events and schedule: push() from the loop's side allocates nothing, refuses
// indices out of range and counts what it drops; a reader created after the publisher wrote
// (transient local) still gets the schedule in force with its names and times, and the events.
#include "tandem/runtime/dds_event_publisher.hpp"

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/runtime/test/dds_test_support.hpp"

namespace tandem::runtime {
namespace dds_event_publisher_test {

CellEventPublisherParams params() {
  CellEventPublisherParams p;
  p.tasks = {"scan_order", "take_cover"};
  p.workers = {"operator", "ur5"};
  p.methods = {"static_plan", "two_layer"};
  p.queue = 4;
  return p;
}

TEST(DdsEventPublisher, PushAllocatesNothingRefusesBadIndicesAndALateReaderGetsTheSchedule) {
  const DdsParticipant participant(dds_test::loopback(126));
  CellEventPublisher pub(participant, params());
  ScheduleRecord s;
  s.time = 3.25;
  s.revision = 2;
  s.method = 1;
  s.cycle = 1;
  s.count = 2;
  s.entries[0] = {1, 0, 3.5, 9.125};
  s.entries[1] = {0, 1, 3.25, 6.0};
  ASSERT_TRUE(pub.push(s));
  long allocations = 0;
  {
    MallocGuard guard;
    for (int i = 0; i < 2000; ++i) pub.push(TaskEventRecord{0.001 * i, i % 2, 1 - i % 2, TaskEventKind::ended, 1, 1});
    allocations = guard.count();
  }
  EXPECT_FALSE(pub.push(TaskEventRecord{1.0, 2, 0, TaskEventKind::started, 0, 1}));  // no task 2
  EXPECT_FALSE(pub.push(TaskEventRecord{1.0, 0, 0, TaskEventKind::started, 2, 1}));  // no method 2
  ScheduleRecord bad = s;
  bad.count = ScheduleRecord::kMaxEntries + 1;
  EXPECT_FALSE(pub.push(bad));
  pub.stop();
  EXPECT_EQ(pub.schedules_published(), 1u);
  EXPECT_EQ(pub.events_published() + pub.dropped(), 2000u + 3u);
  EXPECT_GT(pub.dropped(), 3u);  // a ring of 4 behind 2000 pushes
  EXPECT_EQ(pub.write_errors(), 0u);
  if (MallocGuard::counting()) {
    EXPECT_EQ(allocations, 0);
  }

  // Joins after everything was written.
  DdsReader reader(participant, tandem_msgs_msg_dds__Schedule__desc, kScheduleTopic, DdsQosSpec::event(1));
  int got = 0;
  for (int tries = 0; tries < 50 && got == 0; ++tries)
    got += reader.take(
        [&](const void* p) {
          const auto& m = *static_cast<const tandem_msgs_msg_dds__Schedule_*>(p);
          EXPECT_EQ(m.revision, 2u);
          EXPECT_EQ(std::string(m.method), "two_layer");
          EXPECT_EQ(m.cycle, 1u);
          EXPECT_EQ(m.header.stamp.sec, 3);
          EXPECT_EQ(m.header.stamp.nanosec, 250000000u);
          ASSERT_EQ(m.entries._length, 2u);
          EXPECT_EQ(std::string(m.entries._buffer[0].task), "take_cover");
          EXPECT_EQ(std::string(m.entries._buffer[0].worker), "operator");
          EXPECT_EQ(m.entries._buffer[0].start, 3.5);
          EXPECT_EQ(m.entries._buffer[0].end, 9.125);
          EXPECT_EQ(std::string(m.entries._buffer[1].task), "scan_order");
          EXPECT_EQ(std::string(m.entries._buffer[1].worker), "ur5");
        },
        0.1);
  EXPECT_EQ(got, 1);
  DdsReader events(participant, tandem_msgs_msg_dds__TaskEvent__desc, kEventsTopic, DdsQosSpec::event(64));
  int n = 0;
  // All published ones, up to the 64 kept for late readers.
  const int expected = static_cast<int>(std::min<std::uint64_t>(64, pub.events_published()));
  for (int tries = 0; tries < 20 && n < expected; ++tries)
    n += events.take(
        [&](const void* p) {
          const auto& m = *static_cast<const tandem_msgs_msg_dds__TaskEvent_*>(p);
          EXPECT_EQ(std::string(m.method), "two_layer");
          EXPECT_EQ(m.kind, 1u);
        },
        0.05);
  EXPECT_EQ(n, expected);
}

}  // namespace dds_event_publisher_test
}  // namespace tandem::runtime
