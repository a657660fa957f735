#include "tandem/app/frame_queue.hpp"

#include <gtest/gtest.h>

namespace tandem::app {
namespace {

OutFrame data(std::size_t bytes, std::uint64_t tag) {
  OutFrame f;
  f.binary = true;
  f.header_size = 13;
  f.tap_ns = tag;
  f.payload = std::make_shared<const std::string>(bytes, 'x');
  return f;
}

OutFrame control(const std::string& text) {
  OutFrame f;
  f.control = true;
  f.payload = std::make_shared<const std::string>(text);
  return f;
}

TEST(FrameQueue, AStalledReaderCostsAtMostTheBoundAndDropsTheOldest) {
  FrameQueue q(100, 10'000);
  // Nobody pops: 10 000 frames of 113 bytes (13 header + 100) arrive.
  for (std::uint64_t i = 0; i < 10'000; ++i) q.push(data(100, i));
  EXPECT_LE(q.bytes(), 10'000u);
  EXPECT_LE(q.frames(), 100u);
  EXPECT_LE(q.counters().max_bytes_seen, 10'000u);
  EXPECT_EQ(q.counters().pushed, 10'000u);
  EXPECT_EQ(q.counters().dropped + q.frames(), 10'000u);  // each frame either waits or was dropped
  // The bytes bound binds first (10 000 / 113 = 88 frames); what waits is the newest, in order.
  EXPECT_EQ(q.frames(), 88u);
  std::uint64_t expect = 10'000 - 88;
  while (auto f = q.pop()) EXPECT_EQ(f->tap_ns, expect++);
  EXPECT_EQ(expect, 10'000u);
  EXPECT_EQ(q.bytes(), 0u);
}

TEST(FrameQueue, TheFrameCountBoundsToo) {
  FrameQueue q(3, 1'000'000);
  for (std::uint64_t i = 0; i < 5; ++i) q.push(data(1, i));
  EXPECT_EQ(q.frames(), 3u);
  EXPECT_EQ(q.counters().dropped, 2u);
  EXPECT_EQ(q.pop()->tap_ns, 2u);
}

TEST(FrameQueue, ControlFramesGoFirstAndDataNeverPushesThemOut) {
  FrameQueue q(2, 1'000, 2);
  q.push(data(10, 1));
  q.push(control("serverInfo"));
  for (std::uint64_t i = 2; i < 50; ++i) q.push(data(10, i));
  q.push(control("advertise"));
  q.push(control("status"));  // over the control bound of 2: dropped
  EXPECT_EQ(*q.pop()->payload, "serverInfo");
  EXPECT_EQ(*q.pop()->payload, "advertise");
  EXPECT_EQ(q.pop()->tap_ns, 48u);
  EXPECT_EQ(q.pop()->tap_ns, 49u);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.counters().dropped, 48u);  // 47 of the 49 data frames + 1 status
}

TEST(FrameQueue, AFrameLargerThanTheWholeBoundIsDroppedAndTheRestKept) {
  FrameQueue q(10, 100);
  q.push(data(10, 1));
  q.push(data(1000, 2));
  EXPECT_EQ(q.frames(), 1u);
  EXPECT_EQ(q.counters().dropped, 1u);
  EXPECT_EQ(q.pop()->tap_ns, 1u);
}

}  // namespace
}  // namespace tandem::app
