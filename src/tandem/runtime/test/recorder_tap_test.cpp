#include "tandem/runtime/recorder_tap.hpp"

#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"

namespace tandem::runtime {
namespace {

TEST(RecorderTap, HandsOverEveryCommittedRowOnceInOrderWhileTheLoopRecords) {
  constexpr std::size_t kRows = 20'000;
  Recorder rec({"t", "x"}, kRows);
  std::vector<double> seen;  // only the tap thread touches it until stop()
  RecorderTap tap(rec, [&](const Recorder& r, std::size_t i) {
    seen.push_back(r.at(i, 0));
    EXPECT_EQ(r.at(i, 1), 2.0 * r.at(i, 0));  // a row is complete when the tap reads it
  }, 0.0005);
  tap.start();
  std::thread loop([&] {
    for (std::size_t i = 0; i < kRows; ++i) {
      const double row[] = {static_cast<double>(i), 2.0 * static_cast<double>(i)};
      rec.add_row(row, 2);
      if (i % 1000 == 0) std::this_thread::yield();
    }
    rec.commit();
  });
  loop.join();
  tap.stop();
  ASSERT_EQ(seen.size(), kRows);
  for (std::size_t i = 0; i < kRows; ++i) ASSERT_EQ(seen[i], static_cast<double>(i));
  EXPECT_EQ(tap.rows_tapped(), kRows);
}

TEST(RecorderTap, WithoutTheLastCommitTheOpenRowIsLeftOut) {
  Recorder rec({"t"}, 10);
  std::size_t n = 0;
  RecorderTap tap(rec, [&](const Recorder&, std::size_t) { ++n; });
  tap.start();
  for (int i = 0; i < 3; ++i) {
    const double v = i;
    rec.add_row(&v, 1);
  }
  tap.stop();
  EXPECT_EQ(n, 2u);  // rows 0 and 1; row 2 is committed by the next row or commit()
}

TEST(RecorderTap, RefusesANonPositiveInterval) {
  Recorder rec({"t"}, 1);
  EXPECT_THROW(RecorderTap(rec, [](const Recorder&, std::size_t) {}, 0.0), ConfigError);
}

}  // namespace
}  // namespace tandem::runtime
