#include "tandem/prediction/reaction_policy.hpp"

#include <gtest/gtest.h>

namespace tandem::prediction {
namespace {

PredictionOutput moving(bool decided = false, Intention i = Intention::none) {
  PredictionOutput o;
  o.moving = true;
  o.decided = decided;
  o.intention = i;
  return o;
}

TEST(ReactionPolicy, PausesForAnotherObjectAndResumesWhenTheHandRetracts) {
  ReactionPolicy rp(ReactionParams{});
  EXPECT_EQ(rp.update(0.0, moving(), true), RobotCommand::continue_path);
  EXPECT_EQ(rp.update(0.1, moving(true, Intention::approaching_robot), true),
            RobotCommand::continue_path);
  EXPECT_EQ(rp.update(0.2, moving(true, Intention::other_object), true), RobotCommand::pause);
  EXPECT_EQ(rp.update(0.3, moving(), true), RobotCommand::pause);
  PredictionOutput still;  // the hand places the object: still for less than 1.5 s
  EXPECT_EQ(rp.update(0.4, still, true), RobotCommand::pause);
  EXPECT_EQ(rp.update(1.0, still, true), RobotCommand::pause);
  EXPECT_EQ(rp.update(1.2, moving(), true), RobotCommand::pause);
  EXPECT_EQ(rp.update(1.5, moving(true, Intention::ignore), true), RobotCommand::resume);
  EXPECT_EQ(rp.update(1.6, moving(), true), RobotCommand::continue_path);
  EXPECT_EQ(rp.pauses(), 1);
}

TEST(ReactionPolicy, ResumesAfterTheHandStaysStill) {
  ReactionParams p;
  p.resume_after_still = 1.0;
  ReactionPolicy rp(p);
  rp.update(0.0, moving(true, Intention::other_object), true);
  PredictionOutput still;
  EXPECT_EQ(rp.update(0.5, still, true), RobotCommand::pause);
  EXPECT_EQ(rp.update(1.4, still, true), RobotCommand::pause);
  EXPECT_EQ(rp.update(1.5, still, true), RobotCommand::resume);
  EXPECT_EQ(rp.update(1.6, still, true), RobotCommand::continue_path);
  // Lost tracking does not count as still.
  rp.update(2.0, moving(true, Intention::other_object), true);
  PredictionOutput lost;
  EXPECT_EQ(rp.update(2.5, lost, false), RobotCommand::pause);
  EXPECT_EQ(rp.update(5.0, lost, false), RobotCommand::pause);
  EXPECT_EQ(rp.update(5.1, still, true), RobotCommand::pause);
  EXPECT_EQ(rp.update(6.2, still, true), RobotCommand::resume);
}

TEST(ReactionPolicy, OptionallyPausesWhenAMovementIsLost) {
  ReactionParams p;
  p.pause_on_tracking_loss = true;
  ReactionPolicy rp(p);
  EXPECT_EQ(rp.update(0.0, moving(), false), RobotCommand::pause);
  ReactionPolicy lax(ReactionParams{});
  EXPECT_EQ(lax.update(0.0, moving(), false), RobotCommand::continue_path);
}

// The cell's mapping (docs/prediction-closed-loop.md): a hand going for the robot pauses it, one
// going for another object lets it go on (or slows it); a later "ignore" or a still hand resumes.
TEST(ReactionPolicy, ActionsPerDecisionAreParameters) {
  ReactionParams p;
  p.on_approach = "pause";
  p.on_other_object = "continue";
  ReactionPolicy rp(p);
  EXPECT_EQ(rp.update(0.1, moving(true, Intention::other_object), true),
            RobotCommand::continue_path);
  EXPECT_EQ(rp.update(0.2, moving(true, Intention::approaching_robot), true), RobotCommand::pause);
  EXPECT_TRUE(rp.paused());
  EXPECT_EQ(rp.update(0.3, moving(true, Intention::approaching_robot), true), RobotCommand::pause);
  EXPECT_EQ(rp.pauses(), 1);
  EXPECT_EQ(rp.update(0.5, moving(true, Intention::ignore), true), RobotCommand::resume);
  EXPECT_EQ(rp.update(0.6, moving(), true), RobotCommand::continue_path);

  p.on_other_object = "slow";
  ReactionPolicy slow(p);
  EXPECT_EQ(slow.update(0.1, moving(true, Intention::other_object), true), RobotCommand::slow);
  EXPECT_TRUE(slow.slowed());
  EXPECT_EQ(slow.pauses(), 0);
  PredictionOutput still;
  EXPECT_EQ(slow.update(0.2, still, true), RobotCommand::slow);
  EXPECT_EQ(slow.update(1.8, still, true), RobotCommand::resume);  // still for 1.6 s >= 1.5 s

  p.on_approach = "stop";
  EXPECT_THROW(ReactionPolicy bad(p), ConfigError);
}

}  // namespace
}  // namespace tandem::prediction
