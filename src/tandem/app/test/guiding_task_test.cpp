#include "tandem/app/guiding_task.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tandem::app {
namespace {

const Vec3 kTcp{0.5, 0.0, 0.3}, kHandle{0.5, -0.08, 0.37};

// The laser path lies on the sphere; the intent for the TCP runs at the standoff outside it,
// starts at the TCP, and comes back to the path's start; the hand intent is the TCP target plus
// the handle offset.
TEST(GuidingTask, LaserPathLiesOnTheSphereAndTheIntentKeepsTheStandoff) {
  GuidingTaskParams p;
  p.task = "laser_tracking";
  const GuidingTask task(p, kTcp, kHandle);
  for (const Vec3& x : task.drawn_path(50)) EXPECT_NEAR((x - task.sphere_centre()).norm(), p.sphere_radius, 1e-12);
  EXPECT_LT((task.tcp_target(0.0) - kTcp).norm(), 1e-12);
  for (double tau = task.path_start_tau(); tau <= task.duration(); tau += 0.05)
    EXPECT_NEAR((task.tcp_target(tau) - task.sphere_centre()).norm(), p.sphere_radius + p.standoff, 1e-9);
  EXPECT_LT((task.tcp_target(task.duration()) - task.tcp_target(task.path_start_tau())).norm(), 1e-9);
  EXPECT_LT((task.position(1.0) - task.tcp_target(1.0) - (kHandle - kTcp)).norm(), 1e-12);
}

TEST(GuidingTask, BrushingStaysWithinTheStrokeAndEndsAfterTheLastStroke) {
  GuidingTaskParams p;
  p.task = "brushing";
  const GuidingTask task(p, kTcp, kHandle);
  double ymin = 1, ymax = -1;
  for (double tau = 0; tau <= task.duration() + 1; tau += 0.01) {
    const Vec3 d = task.tcp_target(tau) - kTcp;
    ymin = std::min(ymin, d.y());
    ymax = std::max(ymax, d.y());
    EXPECT_LE(d.x(), 1e-12);
    EXPECT_GE(d.x(), -p.stroke_step * (p.strokes - 1) - 1e-12);
  }
  EXPECT_NEAR(ymin, -0.5 * p.stroke_length, 1e-6);
  EXPECT_NEAR(ymax, 0.5 * p.stroke_length, 1e-6);
  EXPECT_LT(task.rate(task.duration() + 0.5).norm(), 1e-9);  // at rest after the last stroke
}

// Pacing: at zero lag the task clock runs at real time; at a lag of pacing_lag, at half speed.
TEST(GuidingTask, PacingSlowsThePersonWhenTheRobotLags) {
  GuidingTaskParams p;
  p.task = "brushing";
  const GuidingTask task(p, kTcp, kHandle);
  EXPECT_DOUBLE_EQ(task.advance(1.0, 0.0, 0.01), 1.01);
  EXPECT_DOUBLE_EQ(task.advance(1.0, p.pacing_lag, 0.01), 1.005);
  GuidingTaskParams bad;
  bad.push_axis = Vec3::Zero();
  EXPECT_THROW(GuidingTask(bad, kTcp, kHandle), ConfigError);
}

}  // namespace
}  // namespace tandem::app
