// RecorderWriter under a RealtimeExecutor: the loop records, a writer thread drains into CSV.
#include "tandem/runtime/recorder_writer.hpp"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/runtime/test/test_files.hpp"

#include "tandem/core/config.hpp"
#include "tandem/runtime/fake_driver.hpp"
#include "tandem/runtime/realtime_executor.hpp"

namespace tandem::runtime {
namespace recorder_writer_test {

using test_files::temp;
using test_files::text_of;

constexpr int kDof = 6;

std::vector<std::string> lines_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// The recorder tap of the loop: one row per period (index, index / 2, time), and which periods
/// got a row (preallocated).
class Tap final : public Stage {
 public:
  explicit Tap(Recorder& r) : r_(r) { accepted.reserve(8192); }
  const char* name() const noexcept override { return "tap"; }
  void update(Cycle& c) noexcept override {
    if (!r_.new_row()) {
      ++refused;
      return;
    }
    r_.set(0, static_cast<double>(c.index));
    r_.set(1, 0.5 * static_cast<double>(c.index));
    r_.set(2, c.time);
    if (accepted.size() < accepted.capacity()) accepted.push_back(c);
  }
  std::vector<Cycle> accepted;  // read after stop()
  std::uint64_t refused = 0;

 private:
  Recorder& r_;
};

// SCHED_FIFO where permitted, so the loop keeps its rate on this shared machine; the writer
// stays at normal priority, as in a real run.
RealtimeExecutorParams params() {
  RealtimeExecutorParams p;
  p.lock_memory = false;  // MCL_FUTURE would cap every later allocation of the test process
  p.fifo_priority = 30;
  p.watchdog_margin = 0.5;
  return p;
}

FakeDriverParams fake() {
  FakeDriverParams p;
  p.dof = kDof;
  p.period = 0.001;
  p.q_start = JointVec::Zero(kDof);
  return p;
}

// 520 periods at 1 kHz (about 0.5 s) into a ring of 128 rows drained every 2 ms: every row
// the loop recorded is in the CSV once, in order, byte for byte what write_csv makes of the
// same rows, although the ring held at most 128 of them at any time.
TEST(RecorderWriter, EveryRowTheLoopRecordsIsInTheCsvInOrder) {
  constexpr std::size_t kCapacity = 128;
  constexpr std::uint64_t kPeriods = 520;
  Recorder rec({"k", "half", "t"}, kCapacity);
  Tap tap(rec);
  FakeDriver driver(fake());
  Pipeline pipeline;
  pipeline.add(tap);
  RealtimeExecutor exec(driver, pipeline, params());
  const auto csv = temp("signals.csv");
  exec.add_recorder(rec, csv, 0.002);
  exec.start(JointVec::Zero(kDof));
  const auto t0 = std::chrono::steady_clock::now();
  while (exec.periods() < kPeriods &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(1))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  exec.stop();

  const RecorderWriter& w = exec.recorder_writer(0);
  EXPECT_TRUE(w.error().empty()) << w.error();
  ASSERT_GT(tap.accepted.size(), 3 * kCapacity) << "the ring was reused";
  EXPECT_EQ(rec.rows(), tap.accepted.size());
  EXPECT_EQ(w.rows_written(), tap.accepted.size());
  EXPECT_EQ(rec.dropped(), tap.refused);
  EXPECT_EQ(rec.dropped(), 0u) << "a writer 2 ms behind never fills 128 rows";
  EXPECT_EQ(exec.events().count("recorder_drop"), 0u);

  // The same rows through write_csv, from a recorder large enough for all of them.
  Recorder whole({"k", "half", "t"}, tap.accepted.size());
  for (const Cycle& c : tap.accepted) {
    const double row[] = {static_cast<double>(c.index), 0.5 * static_cast<double>(c.index), c.time};
    whole.add_row(row, 3);
  }
  whole.commit();
  whole.write_csv(temp("whole.csv"));
  EXPECT_EQ(text_of(csv), text_of(temp("whole.csv")));
  const std::vector<std::string> lines = lines_of(csv);
  ASSERT_EQ(lines.size(), tap.accepted.size() + 1);
  EXPECT_EQ(lines[0], "k,half,t");
  for (std::size_t i = 1; i < lines.size(); ++i)
    ASSERT_EQ(std::stoll(lines[i]), tap.accepted[i - 1].index) << "line " << i;
  EXPECT_THROW(rec.values("k"), std::logic_error) << "overwritten rows are in the CSV only";
}

// A ring of 8 rows and a writer that does not drain during the run (its interval is 10 s):
// the loop keeps its rate, the rows beyond the 8 are dropped and counted, one event says so,
// and the CSV holds the 8 rows once the writer is stopped (woken, not after its 10 s).
TEST(RecorderWriter, AFullRingWithAStalledWriterDropsAndCountsAndNeverBlocks) {
  Recorder rec({"k", "half", "t"}, 8);
  Tap tap(rec);
  FakeDriver driver(fake());
  Pipeline pipeline;
  pipeline.add(tap);
  RealtimeExecutor exec(driver, pipeline, params());
  const auto csv = temp("stalled.csv");
  exec.add_recorder(rec, csv, 10.0);
  const auto t0 = std::chrono::steady_clock::now();
  exec.start(JointVec::Zero(kDof));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  exec.stop();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // About 200 periods (fewer when this machine preempts the loop); a loop that waited for the
  // writer would have stopped in period 8.
  EXPECT_GE(exec.periods(), 50u);
  EXPECT_EQ(rec.rows(), 8u);
  EXPECT_EQ(tap.refused, exec.periods() - 8);
  EXPECT_EQ(rec.dropped(), tap.refused);
  ASSERT_EQ(exec.events().count("recorder_drop"), 1u);
  for (std::size_t i = 0; i < exec.events().size(); ++i) {
    if (std::string(exec.events()[i].kind) == "recorder_drop") {
      EXPECT_EQ(exec.events()[i].value, 1.0) << "logged at the first drop";
      EXPECT_DOUBLE_EQ(exec.events()[i].time, 0.008) << "period 8";
    }
  }
  const std::vector<std::string> lines = lines_of(csv);
  ASSERT_EQ(lines.size(), 9u);
  for (std::size_t i = 1; i < lines.size(); ++i)
    EXPECT_EQ(std::stoll(lines[i]), static_cast<long long>(i - 1));
  EXPECT_EQ(exec.recorder_writer(0).rows_written(), 8u);
  EXPECT_LT(took, 2.0);
}

TEST(RecorderWriter, AnUnwritablePathFailsAtStartNotInTheLoop) {
  Recorder rec({"k"}, 8);
  FakeDriver driver(fake());
  Pipeline pipeline;
  RealtimeExecutor exec(driver, pipeline, params());
  exec.add_recorder(rec, "/nonexistent-dir/signals.csv");
  EXPECT_THROW(exec.start(JointVec::Zero(kDof)), std::runtime_error);
  EXPECT_FALSE(exec.running());
  EXPECT_THROW(RecorderWriter(rec, temp("x.csv"), 0.0), ConfigError);
}

}  // namespace recorder_writer_test
}  // namespace tandem::runtime
