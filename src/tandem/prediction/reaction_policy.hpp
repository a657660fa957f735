#pragma once
/// What the robot does with the predictions (thesis sec. 5.5.4): a hand going for the robot, or
/// retracting / going far (ignore), lets the robot go on along its path; a hand going for
/// another object nearby pauses it. A pause ends when a later movement is decided as
/// approaching the robot or ignore (e.g. the hand retracts), or when the hand has stayed still
/// for `resume_after_still` — the object has been placed.
///
/// Which decision pauses is a parameter (not in the thesis): the defaults are the thesis's
/// (other object: pause; approaching the robot: continue, a hand-over); a cell whose robot must
/// hold still for a hand coming to its tool or its path sets on_approach = pause and
/// on_other_object = continue, or slow (a reduced path rate, the caller's).

#include <cstdint>
#include <string>

#include "tandem/core/config.hpp"
#include "tandem/prediction/intention_predictor.hpp"

namespace tandem::prediction {

enum class RobotCommand : std::uint8_t {
  continue_path = 0,  ///< follow the planned trajectory
  pause,              ///< hold (issued on every frame while paused)
  resume,             ///< leave the pause or slow-down (issued once, then continue_path)
  slow,               ///< go on at a reduced rate (issued on every frame while slowed)
};
const char* to_string(RobotCommand c) noexcept;

struct ReactionParams {
  double resume_after_still = 1.5;      ///< s the hand must be still before an automatic resume
  bool pause_on_tracking_loss = false;  ///< also pause while a movement is lost in a gap
  /// What a decision does: "continue", "slow" or "pause" ("ignore" always continues).
  std::string on_approach = "continue";   ///< approaching the robot (thesis: continue)
  std::string on_other_object = "pause";  ///< another object nearby (thesis: pause)

  template <class V>
  void visit(V& v) {
    v("resume_after_still", resume_after_still, Range::non_negative(), "s");
    v("pause_on_tracking_loss", pause_on_tracking_loss);
    v("on_approach", on_approach, {"continue", "slow", "pause"});
    v("on_other_object", on_other_object, {"continue", "slow", "pause"});
  }
};

/// The continue / pause / resume state machine. update() is real-time safe.
class ReactionPolicy {
 public:
  explicit ReactionPolicy(const ReactionParams& p);
  /// One frame: `t` is the frame stamp (s), `prediction` the predictor's output of that frame,
  /// `tracking_ok` false when the frame was skipped or the hand lost.
  RobotCommand update(double t, const PredictionOutput& prediction, bool tracking_ok) noexcept;
  bool paused() const noexcept { return state_ == RobotCommand::pause; }
  bool slowed() const noexcept { return state_ == RobotCommand::slow; }
  long pauses() const noexcept { return pauses_; }
  void reset() noexcept;

 private:
  ReactionParams p_;
  RobotCommand on_approach_ = RobotCommand::continue_path;
  RobotCommand on_other_ = RobotCommand::pause;
  RobotCommand state_ = RobotCommand::continue_path;  ///< continue_path, slow or pause
  bool still_ = false;
  double still_since_ = 0.0;
  long pauses_ = 0;
};

}  // namespace tandem::prediction
