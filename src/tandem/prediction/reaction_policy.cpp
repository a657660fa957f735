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
  }
  return "?";
}

ReactionPolicy::ReactionPolicy(const ReactionParams& p) : p_(p) {
  validate_params(p_, "ReactionParams");
}

void ReactionPolicy::reset() noexcept {
  paused_ = false;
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
  const bool was_paused = paused_;
  if (pr.decided) {
    if (pr.intention == Intention::other_object) {
      if (!paused_) ++pauses_;
      paused_ = true;
    } else if (pr.intention == Intention::approaching_robot || pr.intention == Intention::ignore) {
      paused_ = false;
    }
  }
  if (!tracking_ok && p_.pause_on_tracking_loss && pr.moving) {
    if (!paused_) ++pauses_;
    paused_ = true;
  }
  if (paused_ && still_ && t - still_since_ >= p_.resume_after_still) paused_ = false;
  if (paused_) return RobotCommand::pause;
  return was_paused ? RobotCommand::resume : RobotCommand::continue_path;
}

}  // namespace tandem::prediction
