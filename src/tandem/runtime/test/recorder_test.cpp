#include "tandem/runtime/recorder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tandem/runtime/test/test_files.hpp"

#include "tandem/core/malloc_guard.hpp"

namespace tandem::runtime {
namespace {

using test_files::temp;
using test_files::text_of;

TEST(Recorder, WritesTheCsvFormatOfTheRunFolder) {
  Recorder r({"t", "x", "flag"}, 4);
  r.new_row();
  r.set(0, 0.001);
  r.set(1, 1.0 / 3.0);
  r.set(2, 1.0);
  r.new_row();  // x and flag left unset: nan
  r.set(0, 12345.678901234);
  const double row[] = {2.5, -std::numeric_limits<double>::infinity(), 0.0};
  r.add_row(row, 3);
  r.write_csv(temp("tandem_recorder_test.csv"));
  // %.9g, and "nan" for anything not finite.
  EXPECT_EQ(text_of(temp("tandem_recorder_test.csv")),
            "t,x,flag\n0.001,0.333333333,1\n12345.6789,nan,nan\n2.5,nan,0\n");
  EXPECT_EQ(r.values("x").size(), 3u);
  EXPECT_DOUBLE_EQ(r.values("t")[2], 2.5);
  EXPECT_THROW(r.channel("nope"), std::out_of_range);
}

TEST(Recorder, RecordingAllocatesNothingAndCountsRowsBeyondItsCapacity) {
  Recorder r({"a", "b"}, 100);
  long allocations = 0;
  {
    MallocGuard guard;
    for (int k = 0; k < 150; ++k) {
      if (r.new_row()) r.set(0, k);
      r.set(1, 2.0 * k);  // ignored once full
      r.set(7, 1.0);      // out of range: ignored
    }
    allocations = guard.count();
  }
  if (!MallocGuard::counting()) GTEST_SKIP() << "allocations cannot be counted in this build";
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(r.rows(), 100u);
  EXPECT_EQ(r.dropped(), 50u);
  EXPECT_EQ(r.at(99, 0), 99.0);
  EXPECT_EQ(r.at(99, 1), 198.0);
}

TEST(Recorder, DrainingAtCheckpointsGivesTheSameFileAsOneWrite) {
  Recorder r({"t", "v"}, 10);
  const auto drained = temp("tandem_recorder_drained.csv");
  for (int k = 0; k < 4; ++k) r.add_row(std::array<double, 2>{k * 0.1, k * k * 1.5}.data(), 2);
  EXPECT_EQ(r.drain(drained), 3u) << "the fourth row is not committed yet";
  r.commit();
  EXPECT_EQ(r.drain(drained), 1u);
  for (int k = 4; k < 7; ++k) r.add_row(std::array<double, 2>{k * 0.1, k * k * 1.5}.data(), 2);
  r.commit();
  EXPECT_EQ(r.drain(drained), 3u);
  EXPECT_EQ(r.drain(drained), 0u);
  r.write_csv(temp("tandem_recorder_whole.csv"));
  const std::string text = text_of(drained);
  EXPECT_EQ(text, text_of(temp("tandem_recorder_whole.csv")));
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 8) << "the header once, then 7 rows";
}

// A writer thread drains while the loop records: the file holds every row exactly once, each
// complete (the loop writes a row's channels one by one, the writer sees only committed rows).
TEST(Recorder, AWriterThreadDrainsWhileTheLoopRecords) {
  constexpr int kRows = 20000;
  Recorder r({"k", "twice", "square"}, kRows);
  const auto path = temp("tandem_recorder_thread.csv");
  std::atomic<bool> stop{false};
  std::size_t drained = 0;
  std::thread writer([&] {
    while (!stop.load()) drained += r.drain(path);
  });
  for (int k = 0; k < kRows; ++k) {
    r.new_row();
    r.set(0, k);
    r.set(1, 2.0 * k);
    r.set(2, static_cast<double>(k) * k);
  }
  r.commit();
  stop = true;
  writer.join();
  drained += r.drain(path);
  EXPECT_EQ(drained, static_cast<std::size_t>(kRows));
  r.write_csv(temp("tandem_recorder_thread_whole.csv"));
  EXPECT_EQ(text_of(path), text_of(temp("tandem_recorder_thread_whole.csv")));
}

// The buffer is a ring: a drained row's slot takes a later row, so 3 rows of memory record 10
// rows when drained in between; without draining, the rows beyond the ring are dropped.
TEST(Recorder, DrainedSlotsTakeLaterRowsAndAFullRingDrops) {
  Recorder r({"k"}, 3);
  const auto drained = temp("tandem_recorder_ring.csv");
  std::string expected = "k\n";
  for (int k = 0; k < 10; ++k) {
    const double v = k;
    ASSERT_TRUE(r.add_row(&v, 1)) << "row " << k;
    r.commit();
    r.drain(drained);
    expected += std::to_string(k) + "\n";
  }
  EXPECT_EQ(text_of(drained), expected);
  EXPECT_EQ(r.rows(), 10u);
  EXPECT_EQ(r.drained(), 10u);
  EXPECT_THROW(r.values("k"), std::logic_error);
  EXPECT_THROW(r.write_csv(temp("tandem_recorder_ring_whole.csv")), std::logic_error);
  // Nothing drained now: three more fit, the fourth is dropped; a drain frees the slots again.
  for (int k = 10; k < 14; ++k) {
    const double v = k;
    EXPECT_EQ(r.add_row(&v, 1), k < 13) << "row " << k;
  }
  EXPECT_EQ(r.dropped(), 1u);
  r.commit();
  EXPECT_EQ(r.drain(drained), 3u);
  const double v = 14;
  EXPECT_TRUE(r.add_row(&v, 1));
  EXPECT_EQ(r.at(r.rows() - 1, 0), 14.0);
}

}  // namespace
}  // namespace tandem::runtime
