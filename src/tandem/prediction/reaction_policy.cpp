#include "tandem/prediction/reaction_policy.hpp"

namespace tandem::prediction {

const char* to_string(RobotCommand c) noexcept {
  switch (c) {
    case RobotCommand::continue_path:
      return "continue";
    case RobotCommand::pause:
      return "pause";
    case RobotCommand::resume:
      return "resume";
    case RobotCommand::slow:
      return "slow";
  }
  return "?";
}

namespace {
RobotCommand action(const std::string& s) {
  return s == "pause"  ? RobotCommand::pause
         : s == "slow" ? RobotCommand::slow
                       : RobotCommand::continue_path;
}
}  // namespace

ReactionPolicy::ReactionPolicy(const ReactionParams& p) : p_(p) {
  validate_params(p_, "ReactionParams");
  on_approach_ = action(p_.on_approach);
  on_other_ = action(p_.on_other_object);
}

void ReactionPolicy::reset() noexcept {
  state_ = RobotCommand::continue_path;
  still_ = false;
  still_since_ = 0.0;
}

RobotCommand ReactionPolicy::update(double t, const PredictionOutput& pr,
                                    bool tracking_ok) noexcept {
  if (pr.moving || !tracking_ok) {
    still_ = false;
  } else if (!still_) {
    still_ = true;
    still_since_ = t;
  }
  const bool was_held = state_ != RobotCommand::continue_path;
  auto enter = [&](RobotCommand a) {
    if (a == RobotCommand::pause && state_ != RobotCommand::pause) ++pauses_;
    state_ = a;
  };
  if (pr.decided) {
    if (pr.intention == Intention::other_object)
      enter(on_other_);
    else if (pr.intention == Intention::approaching_robot)
      enter(on_approach_);
    else if (pr.intention == Intention::ignore)
      enter(RobotCommand::continue_path);
  }
  if (!tracking_ok && p_.pause_on_tracking_loss && pr.moving) enter(RobotCommand::pause);
  if (state_ != RobotCommand::continue_path && still_ && t - still_since_ >= p_.resume_after_still)
    state_ = RobotCommand::continue_path;
  if (state_ != RobotCommand::continue_path) return state_;
  return was_held ? RobotCommand::resume : RobotCommand::continue_path;
}

}  // namespace tandem::prediction
