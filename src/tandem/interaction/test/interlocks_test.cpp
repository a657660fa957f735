#include "tandem/interaction/interlocks.hpp"

#include <gtest/gtest.h>

namespace tandem::interaction {
namespace {

TEST(Interlocks, NormalGuidingPasses) {
  Interlocks il(InterlockParams{});
  for (int k = 0; k < 5000; ++k) {
    const double t = 0.001 * k;
    const double f = 20 + 10 * std::sin(t), v = 0.3 + 0.2 * std::sin(t);
    ASSERT_EQ(il.check(true, f, 0.5, v, 0.001), Status::ok) << t;
  }
  // Release: the robot coasts for a while without force: still fine.
  for (int k = 0; k < 1000; ++k)
    ASSERT_EQ(il.check(true, 0.0, 0.0, 0.1 * std::exp(-k * 0.004), 0.001), Status::ok);
}

TEST(Interlocks, TripsLatchAndName) {
  InterlockParams p;
  Interlocks il(p);
  EXPECT_EQ(il.check(true, 200, 0, 0.1, 0.001), Status::fault);
  EXPECT_EQ(il.trip(), InterlockTrip::max_force);
  EXPECT_EQ(il.check(true, 0, 0, 0, 0.001), Status::fault) << "latched";
  il.reset();
  // A torque beyond its limit with the force within its own is named for the torque.
  EXPECT_EQ(il.check(true, 80, p.max_contact_torque + 1, 0.1, 0.001), Status::fault);
  EXPECT_EQ(il.trip(), InterlockTrip::max_torque);
  EXPECT_EQ(to_string(il.trip()), "max_torque");
  il.reset();
  Status s = Status::ok;
  for (int k = 0; k < 400 && s == Status::ok; ++k)
    s = il.check(true, 40, 0, 0.0, 0.001);  // pushing a blocked robot
  EXPECT_EQ(s, Status::fault);
  EXPECT_EQ(il.trip(), InterlockTrip::force_without_motion);
  il.reset();
  s = Status::ok;
  for (int k = 0; k < 3000 && s == Status::ok; ++k)
    s = il.check(true, 0, 0, 0.2, 0.001);  // runaway
  EXPECT_EQ(il.trip(), InterlockTrip::motion_without_force);
  il.reset();
  EXPECT_EQ(il.check(false, 30, 0, 0.2, 0.001), Status::limited);
  EXPECT_EQ(il.trip(), InterlockTrip::enabling_released);
  EXPECT_EQ(il.check(true, 30, 0, 0.2, 0.001), Status::ok);
  EXPECT_EQ(il.check(true, std::nan(""), 0, 0.2, 0.001), Status::fault);
}

}  // namespace
}  // namespace tandem::interaction
