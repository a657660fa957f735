#pragma once
/// The walk-through experiment's robot program as one 1 kHz stage (thesis ch. 2): teach the
/// painting path by walk-through, pause (the playback is built on the worker lane meanwhile),
/// approach the taught start with a minimum-jerk joint move, re-zero the F/T compensation
/// (eq. 2.7), play back with nobody touching. It sees the robot only through the cycle's
/// measurement and command, so any RobotDriver can run it; the simulated operator and the
/// ground-truth metrics are stages of the runner.

#include <memory>
#include <string>

#include "tandem/app/painting_path.hpp"
#include "tandem/app/scenario.hpp"
#include "tandem/interaction/contact_sensing.hpp"
#include "tandem/interaction/walkthrough.hpp"
#include "tandem/motion/joint_playback.hpp"
#include "tandem/motion/taught_path.hpp"
#include "tandem/runtime/stage.hpp"
#include "tandem/runtime/supervisor.hpp"
#include "tandem/runtime/worker_lane.hpp"

namespace tandem::app {

enum class WalkthroughPhase { teach, pause, approach, playback, done };

class WalkthroughStage : public runtime::Stage {
 public:
  /// s.walkthrough's controller, playback and pause; `path` ends the teaching and gives the
  /// spray flag of the taught samples. Not owned: s, path, lane.
  WalkthroughStage(const Scenario& s, const PaintingPath& path, double period, runtime::WorkerLane& lane);
  const char* name() const noexcept override { return "walkthrough"; }
  void update(runtime::Cycle& c) noexcept override;
  /// Behind a Supervisor (added before this stage): while it holds the robot, the approach and
  /// the playback wait, their clock stopped, and go on from where the robot was held (else the
  /// reference would run ahead and the resume be a dash in joint space at full speed). Not
  /// owned. Without one (the in-process run) nothing holds.
  void follow(const runtime::Supervisor& s) noexcept { supervisor_ = &s; }
  long held_periods() const noexcept { return held_periods_; }

  /// What this period did: the phase whose step ran (`branch`) and the phase after it.
  WalkthroughPhase branch() const noexcept { return branch_; }
  WalkthroughPhase phase() const noexcept { return phase_; }
  bool done() const noexcept { return phase_ == WalkthroughPhase::done; }
  /// Teaching: the controller's status and guiding flag, and its contact estimate (world).
  int status() const noexcept { return status_; }
  bool guiding() const noexcept { return guiding_; }
  /// Teaching and playback: contact estimate (world, N); playback: static-only estimate too.
  const Vec3& contact_force_W() const noexcept { return fc_; }
  const Vec3& static_force_W() const noexcept { return fs_; }
  /// Playback: |contact| (dynamic and static-only compensation, N) and the playback time (s).
  double contact() const noexcept { return contact_; }
  double contact_static() const noexcept { return contact_static_; }
  double playback_time() const noexcept { return tp_; }

  const motion::TaughtPath& taught() const noexcept { return taught_; }
  /// Built on the worker lane (null until then, or when the path cannot be played back).
  const motion::JointPlayback* playback() const noexcept { return build_.done() ? build_.playback.get() : nullptr; }
  const std::string& playback_error() const noexcept { return build_.error; }
  const interaction::WalkthroughController& controller() const noexcept { return controller_; }
  const interaction::ContactSensing& contact_sensing() const noexcept { return monitor_; }
  long faulted_periods() const noexcept { return faults_; }
  bool rezero_ok() const noexcept { return rezero_ok_; }
  /// The first interlock trip while teaching ("" if none), formatted after the run.
  std::string first_trip() const;

  static constexpr double kApproachTime = 1.0;  // s

 private:
  /// Builds the JointPlayback (it allocates, and throws for a taught sample beyond a joint
  /// limit) off the control period.
  struct PlaybackJob : runtime::Job {
    PlaybackJob(const motion::TaughtPath& taught, const model::RobotDescription& robot, const motion::PlaybackParams& params)
        : taught_(taught), robot_(robot), params_(params) {}
    void run() override;
    const motion::TaughtPath& taught_;
    const model::RobotDescription& robot_;
    const motion::PlaybackParams& params_;
    std::unique_ptr<motion::JointPlayback> playback;  // the result
    std::string error;                                // or why there is none
  };
  /// The first trip, kept as numbers in the loop.
  struct Trip {
    bool set = false;
    interaction::InterlockTrip trip = interaction::InterlockTrip::none;
    double time = 0, force = 0, speed = 0;
  };

  const Scenario& s_;
  const PaintingPath& path_;
  double period_;
  runtime::WorkerLane& lane_;
  interaction::WalkthroughController controller_;
  std::size_t posted_ = 0;  // controller events posted to the cell's log
  interaction::ContactSensing monitor_;
  motion::TaughtPath taught_;
  PlaybackJob build_;
  WalkthroughPhase phase_ = WalkthroughPhase::teach, branch_ = WalkthroughPhase::teach;
  JointVec last_command_, approach_to_;
  double t_phase_ = 0;
  double last_t_ = 0;
  const runtime::Supervisor* supervisor_ = nullptr;
  long held_periods_ = 0;  // approach and playback periods the supervisor held
  bool first_ = true, guiding_ = false, rezero_ok_ = false;
  int status_ = 0;
  long faults_ = 0;
  Vec3 fc_{Vec3::Zero()}, fs_{Vec3::Zero()};
  double contact_ = 0, contact_static_ = 0, tp_ = 0;
  Trip first_trip_;
};

}  // namespace tandem::app
