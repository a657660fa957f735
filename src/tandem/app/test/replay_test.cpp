#include "tandem/app/replay.hpp"

#include <chrono>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

namespace tandem::app {
namespace {

/// Keeps what it was given.
class Collect : public runtime::LogSink {
 public:
  void add_channel(const runtime::LogChannel& c) override {
    std::lock_guard g(m_);
    channels_.push_back(c.id);
  }
  void write(const runtime::LogMessage& msg) override {
    std::lock_guard g(m_);
    times_.push_back(msg.log_time_ns);
  }
  std::vector<std::uint64_t> times() const {
    std::lock_guard g(m_);
    return times_;
  }
  std::vector<std::uint16_t> channels() const {
    std::lock_guard g(m_);
    return channels_;
  }

 private:
  mutable std::mutex m_;
  std::vector<std::uint64_t> times_;
  std::vector<std::uint16_t> channels_;
};

/// Messages every 10 ms of cell time for 1 s on channel 1.
ReplayLog ten_ms_log() {
  ReplayLog log;
  log.channels.push_back({1, "/plot/safety", "tandem.SafetyPlot", "jsonschema", "{}", "json"});
  for (std::uint64_t i = 0; i <= 100; ++i) log.messages.push_back({1, i * 10'000'000, "{}"});
  return log;
}

template <class F>
bool wait_for(F f) {
  for (int i = 0; i < 500; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST(Replayer, UnpacedItWritesEveryMessageInOrderAndWaitsAtTheEnd) {
  const ReplayLog log = ten_ms_log();
  Collect sink;
  ReplayOptions o;
  o.speed = 0.0;
  Replayer r(log, sink, o);
  EXPECT_EQ(sink.channels(), std::vector<std::uint16_t>{1});
  std::thread t([&] { r.run(); });
  ASSERT_TRUE(wait_for([&] { return r.at_end(); }));
  r.stop();
  t.join();
  std::vector<std::uint64_t> expect;
  for (const auto& m : log.messages) expect.push_back(m.log_time_ns);
  EXPECT_EQ(sink.times(), expect);
}

TEST(Replayer, PacedAtTenTimesOneSecondTakesAboutATenth) {
  const ReplayLog log = ten_ms_log();
  Collect sink;
  ReplayOptions o;
  o.speed = 10.0;
  Replayer r(log, sink, o);
  const auto t0 = std::chrono::steady_clock::now();
  std::thread t([&] { r.run(); });
  ASSERT_TRUE(wait_for([&] { return r.at_end(); }));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.stop();
  t.join();
  // The pacing's lower bound is exact (the last message is due at 0.1 s); the upper is loose.
  EXPECT_GE(wall, 0.099);
  EXPECT_LT(wall, 2.0);
}

TEST(Replayer, PauseStepAndSeek) {
  const ReplayLog log = ten_ms_log();
  Collect sink;
  ReplayOptions o;
  o.speed = 0.0;
  Replayer r(log, sink, o);
  r.control({ReplayControl::Action::pause, 0.0});  // paused before it starts: nothing goes out
  std::thread t([&] { r.run(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(sink.times().empty());
  r.control({ReplayControl::Action::step, 0.0});  // 20 ms: the messages at 0 and 10 ms
  ASSERT_TRUE(wait_for([&] { return sink.times().size() == 2; }));
  r.control({ReplayControl::Action::seek, 0.5});  // paused seek: the 20 ms at 0.5 s
  ASSERT_TRUE(wait_for([&] { return sink.times().size() == 4; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::vector<std::uint64_t> got = sink.times();
  EXPECT_EQ(got, (std::vector<std::uint64_t>{0, 10'000'000, 500'000'000, 510'000'000}));
  r.control({ReplayControl::Action::resume, 0.0});  // the rest, from 0.52 s
  ASSERT_TRUE(wait_for([&] { return r.at_end(); }));
  r.stop();
  t.join();
  EXPECT_EQ(sink.times().size(), 4u + 49u);  // 0.52 s to 1 s
  EXPECT_EQ(sink.times().back(), 1'000'000'000u);
}

}  // namespace
}  // namespace tandem::app
