#pragma once
/// The robot-coaching cycle of thesis ch. 4 (fig. 4.1), one call per control period, built
/// like the walk-through cycle (walkthrough.hpp) from the same parts: measured joints + F/T
/// reading -> FK -> Kalman estimate of the sensor motion -> dynamic tool compensation (eq.
/// 2.3-2.8) -> coaching admittance around the reference x_d(t) with variable stiffness, energy
/// tank, braking damper and state machine (coaching_admittance.hpp) -> inverse kinematics ->
/// joint limits -> joint position set-points. Real-time safe.
///
/// Faults (NaN/Inf or saturated wrench, a pose jump, a lost F/T packet, a bad period, a bad
/// reference): the cycle returns `fault` or `invalid_input`, the robot holds its last set-point,
/// the admittance stops (phase, stiffness and tank unchanged), and the event is kept in a
/// fixed-size list. It resumes on the next good period.

#include <array>

#include "tandem/interaction/coaching_admittance.hpp"
#include "tandem/interaction/contact_sensing.hpp"
#include "tandem/interaction/walkthrough.hpp"
#include "tandem/motion/joint_limiter.hpp"

namespace tandem::interaction {

struct CoachingControllerParams {
  CoachingAdmittanceParams coaching;
  ContactSensingParams sensing;
  double limit_margin = 0.95;  ///< fraction of the joint velocity/acceleration limits used

  template <class V>
  void visit(V& v) {
    v.section("coaching", coaching);
    v.section("sensing", sensing);
    v("limit_margin", limit_margin, Range::open_closed(0.0, 1.0));
  }
};

struct CoachingInput {
  JointVec q;                     ///< measured joint positions, rad
  Wrench ft;                      ///< F/T reading, sensor frame, load convention
  bool ft_valid = true;           ///< false: the sensor packet of this period was lost
  CoachingReference reference;    ///< x_d(t) of the TCP (world)
  bool on_retained_path = false;  ///< rejoining: the joined path has reached the retained path
  double dt = 0.001;              ///< s since the last call
  /// The enabling switch (dead-man) of hand guiding, which coaching is: released, the hand's
  /// wrench moves nothing (the robot keeps to its path; a correction under way ends as a
  /// release and rejoins).
  bool enabling = true;
};

struct CoachingOutput {
  JointVec q_command;  ///< set-points for the drive
  Status status = Status::ok;
  ContactReading sensing;
  CoachingAdmittanceOutput coaching;
};

class CoachingController {
 public:
  CoachingController(const model::RobotDescription& robot, const model::ToolDescription& tool,
                     const CoachingControllerParams& p);
  /// Starts tracking at rest at q: zeroes the sensor with the tool attached (eq. 2.7), holds q;
  /// the first reference is the TCP pose at q.
  Status reset(const JointVec& q, const Wrench& ft_at_rest) noexcept;
  Status update(const CoachingInput& in, CoachingOutput& out) noexcept;

  struct EventRecord {
    double time;
    WalkthroughEvent event;
  };
  static constexpr std::size_t kMaxEvents = 256;
  std::size_t event_count() const noexcept { return event_count_; }
  const EventRecord& event(std::size_t i) const noexcept { return events_[i]; }
  std::size_t stored_events() const noexcept { return std::min(event_count_, kMaxEvents); }
  const CoachingAdmittance& coaching() const noexcept { return coaching_; }
  const ContactSensing& sensing() const noexcept { return sensing_; }

 private:
  void note(WalkthroughEvent e) noexcept;
  Status hold(CoachingOutput& out, Status s) noexcept;

  CoachingControllerParams p_;
  ContactSensing sensing_;
  CoachingAdmittance coaching_;
  motion::JointLimiter limiter_;
  JointVec q_cmd_;
  double time_ = 0.0;
  std::array<EventRecord, kMaxEvents> events_{};
  std::size_t event_count_ = 0;
};

}  // namespace tandem::interaction
