// The control node's end of the tracking in real-time mode (TrackingLink's stage): the 1 kHz
// update allocates nothing, passes the tracking node's capsules on as they came, and makes the
// person unknown when they are older than the fusion's camera timeout or their writer is gone.
#include "tandem/app/tracking_link.hpp"

#include <chrono>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::app {
namespace tracking_link_test {

constexpr int kDomain = 162;  // docs/distribution.md: node tests 160..162

bool wait_until(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

void publish(runtime::DdsWriter& w, double stamp) {
  runtime::BodyCapsulesSample c;
  c.stamp = stamp;
  c.known = true;
  c.body.parts[0].usable = true;
  c.body.parts[0].capsule = {Vec3(0.5, 0.1, 0.2), Vec3(0.5, 0.1, 0.6), 0.12};
  const std::string frame = kNodeBaseFrame;
  const auto msg = runtime::encode(c, frame);
  w.write(&msg);
}

TEST(TrackingLink, RealtimeStageAllocatesNothingAndMakesAStaleOrDeadTrackerUnknown) {
  runtime::DdsParams dp;
  dp.domain_id = kDomain;
  dp.config = runtime::loopback_config();
  const runtime::DdsParticipant participant(dp);
  SafetyScenario s;  // fusion camera_timeout: 0.3 s
  NodeOptions o;     // real time, lease 0.3 s
  TrackingLink link(participant, s, o);
  runtime::Latest<TrackedPerson> out;
  const std::unique_ptr<runtime::Stage> stage = link.make_stage({0, 1, false}, out);
  auto writer = std::make_unique<runtime::DdsWriter>(
      participant, tandem_msgs_msg_dds__BodyCapsules__desc, kNodeCapsulesTopic, node_qos(o));
  ASSERT_TRUE(wait_until([&] { return writer->matched() > 0; }, 10.0));
  publish(*writer, 1.0);
  ASSERT_TRUE(wait_until(
      [&] { return link.summary()["capsules_accepted"].get<std::uint64_t>() > 0; }, 10.0));
  ASSERT_TRUE(wait_until(
      [&] {  // the watcher has seen the writer alive
        runtime::Cycle c;
        c.time = 1.0;
        stage->update(c);
        TrackedPerson p;
        out.read(p);
        return p.known;
      },
      10.0));

  // 1.0 .. 1.3 s: known, the capsules as sent; past the timeout: unknown. No allocation.
  TrackedPerson p;
  long allocations = 0;
  bool known_within = true, known_after = false;
  {
    MallocGuard guard;
    for (int k = 0; k <= 600; ++k) {
      runtime::Cycle c;
      c.index = k;
      c.time = 1.0 + 0.001 * k;
      stage->update(c);
      out.read(p);
      if (c.time <= 1.0 + s.fusion.camera_timeout - 1e-9) known_within = known_within && p.known;
      if (c.time > 1.0 + s.fusion.camera_timeout + 1e-9) known_after = known_after || p.known;
    }
    allocations = guard.count();
  }
  EXPECT_TRUE(known_within);
  EXPECT_FALSE(known_after);
  EXPECT_EQ(p.body.parts[0].capsule.radius, 0.12);
  EXPECT_EQ(p.time, 1.0);
  if (MallocGuard::counting()) {
    EXPECT_EQ(allocations, 0);
  }

  // A fresh sample makes it known again; the writer gone (its lease, or here its deletion)
  // makes it unknown although the stamp is fresh.
  publish(*writer, 5.0);
  ASSERT_TRUE(wait_until([&] {
    runtime::Cycle c;
    c.time = 5.0;
    stage->update(c);
    out.read(p);
    return p.known;
  }, 10.0));
  writer.reset();
  EXPECT_TRUE(wait_until([&] {
    runtime::Cycle c;
    c.time = 5.0;
    stage->update(c);
    out.read(p);
    return !p.known;
  }, 5.0));
  const nlohmann::json events = link.summary()["events"];
  ASSERT_GE(events.size(), 3u);  // unknown at the start, known, lost (stale), known, lost (gone)
  EXPECT_FALSE(events.back()["writers_alive"].get<bool>());
  EXPECT_TRUE(events.back()["lost"].get<bool>());
}

}  // namespace tracking_link_test
}  // namespace tandem::app
