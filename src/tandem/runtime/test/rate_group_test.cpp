#include "tandem/runtime/rate_group.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "tandem/core/config.hpp"

namespace tandem::runtime {
namespace {

RateGroupParams every(double period, int phase = 0) {
  RateGroupParams p;
  p.period = period;
  p.phase = phase;
  return p;
}

// 30 Hz beside 1 kHz is 33.3 base periods: the nearest whole multiple, and the group's period
// is the rounded one (30.30 Hz), not the one asked for.
TEST(RateSchedule, RoundsThePeriodToTheNearestWholeMultipleOfTheBase) {
  const RateSchedule s = rate_schedule(0.001, every(1.0 / 30.0));
  EXPECT_EQ(s.divisor, 33);
  EXPECT_DOUBLE_EQ(s.period, 0.033);
  EXPECT_EQ(rate_schedule(0.004, every(1.0 / 30.0)).divisor, 8);  // 8.33: 31.25 Hz
  EXPECT_EQ(rate_schedule(0.001, every(0.0336)).divisor, 34);     // 33.6 rounds up
  EXPECT_EQ(rate_schedule(0.001, every(0.001)).divisor, 1);
  RateGroupParams d;
  d.divisor = 10;
  d.period = 0.5;  // ignored once the divisor is set
  EXPECT_EQ(rate_schedule(0.004, d).divisor, 10);
  EXPECT_DOUBLE_EQ(rate_schedule(0.004, d).period, 0.04);
}

TEST(RateSchedule, RefusesPeriodsShorterThanTheBaseAndPhasesOutsideTheDivisor) {
  EXPECT_THROW(rate_schedule(0.001, every(0.0009)), ConfigError);
  EXPECT_THROW(rate_schedule(0.001, every(0.0)), ConfigError);
  EXPECT_THROW(rate_schedule(0.001, every(std::numeric_limits<double>::quiet_NaN())), ConfigError);
  EXPECT_THROW(rate_schedule(0.001, every(0.033, 33)), ConfigError);
  EXPECT_THROW(rate_schedule(0.001, every(0.033, -1)), ConfigError);
  RateGroupParams d;
  d.divisor = -3;
  EXPECT_THROW(rate_schedule(0.001, d), ConfigError);
  EXPECT_NO_THROW(rate_schedule(0.001, every(0.033, 32)));
}

TEST(RateSchedule, IsDueInTheBasePeriodsOfItsPhase) {
  const RateSchedule s = rate_schedule(0.001, every(0.005, 2));
  std::vector<std::int64_t> due;
  for (std::int64_t k = 0; k < 20; ++k)
    if (s.due(k)) due.push_back(k);
  EXPECT_EQ(due, (std::vector<std::int64_t>{2, 7, 12, 17}));
}

}  // namespace
}  // namespace tandem::runtime
