#pragma once
/// The walk-through programming cycle of thesis ch. 2 (fig. 2.2), one call per control period:
/// measured joints + F/T reading -> FK -> Kalman estimate of the sensor motion -> dynamic tool
/// compensation (eq. 2.3-2.8) -> interlocks -> stability adaptation of M and D (ch. 3: ψ of
/// eq. 3.8 with the Cartesian bounds of eq. 3.1-3.2, Algorithm 1, or a baseline) -> Cartesian
/// admittance (eq. 2.2 / 3.4) -> inverse kinematics -> joint limits -> joint position
/// set-points. Real-time safe.
///
/// Faults (NaN/Inf or saturated wrench, a pose jump, a lost F/T packet, a tripped interlock):
/// the cycle returns `fault`, the robot holds the last set-point, the admittance stops, and
/// the event is kept in a fixed-size event list. Sensor faults clear on the next good period;
/// interlock trips latch until clear_fault().

#include <array>

#include "tandem/interaction/admittance.hpp"
#include "tandem/interaction/contact_sensing.hpp"
#include "tandem/interaction/interlocks.hpp"
#include "tandem/interaction/stability_adaptation.hpp"
#include "tandem/motion/joint_limiter.hpp"

namespace tandem::interaction {

struct WalkthroughParams {
  AdmittanceParams admittance;
  ContactSensingParams sensing;
  InterlockParams interlocks;
  StabilityParams stability;   ///< ch. 3; method none keeps M(0), D(0)
  double limit_margin = 0.95;  ///< fraction of the joint velocity/acceleration limits used

  template <class V>
  void visit(V& v) {
    v.section("admittance", admittance);
    v.section("sensing", sensing);
    v.section("interlocks", interlocks);
    v.section("stability", stability);
    v("limit_margin", limit_margin, Range::open_closed(0.0, 1.0));
  }
};

struct WalkthroughInput {
  JointVec q;            ///< measured joint positions, rad
  Wrench ft;             ///< F/T reading, sensor frame, load convention
  bool ft_valid = true;  ///< false: the sensor packet of this period was lost
  bool enabling = true;  ///< the dead-man switch on the handle
  double dt = 0.001;     ///< s since the last call
  /// Measured joint velocities, rad/s, for the J̇q̇ term of the bounds (eq. 3.2); leave empty
  /// (size 0) to use the difference of successive measured positions.
  JointVec qd = JointVec();
};

enum class WalkthroughEvent : std::uint8_t {
  bad_joint_state,
  bad_wrench,
  saturated_wrench,
  pose_jump,
  lost_packet,
  interlock,
  ik_failed,
  bad_period  ///< dt outside [10 µs, 1 s]
};
std::string_view to_string(WalkthroughEvent e) noexcept;

/// The first fault among one period's joint reading (`q_ok`: right size, finite), F/T packet and
/// contact sensing (`sense`: ContactSensing::update's status), in the order the guiding
/// controllers (walk-through, coaching) check them; false if there is none.
bool sensing_fault(bool q_ok, const Wrench& ft, bool ft_valid, const ContactReading& sensing,
                   Status sense, WalkthroughEvent& event) noexcept;

struct WalkthroughOutput {
  JointVec q_command;  ///< set-points for the drive
  Status status = Status::ok;
  bool guiding = false;  ///< the admittance is driving the robot this period
  InterlockTrip trip = InterlockTrip::none;
  ContactReading sensing;
  AdmittanceState admittance;
  StabilityOutput stability;  ///< ψ, detection, M and D used this period, tank energy
};

class WalkthroughController {
 public:
  WalkthroughController(const model::RobotDescription& robot, const model::ToolDescription& tool,
                        const WalkthroughParams& p);
  /// Starts at rest at q: zeroes the sensor with the tool attached (eq. 2.7) and holds q.
  Status reset(const JointVec& q, const Wrench& ft_at_rest) noexcept;
  /// Re-zeroes during a pause (the estimated sensor speed must be below 1 mm/s and 0.01 rad/s,
  /// else invalid_input and nothing changes).
  Status rezero(const JointVec& q, const Wrench& ft) noexcept;
  Status update(const WalkthroughInput& in, WalkthroughOutput& out) noexcept;
  /// Clears a latched interlock trip (an operator acknowledgement).
  void clear_fault() noexcept;

  struct EventRecord {
    double time;
    WalkthroughEvent event;
  };
  static constexpr std::size_t kMaxEvents = 256;
  /// Events so far (the oldest are kept; the count goes on).
  std::size_t event_count() const noexcept { return event_count_; }
  const EventRecord& event(std::size_t i) const noexcept { return events_[i]; }
  std::size_t stored_events() const noexcept { return std::min(event_count_, kMaxEvents); }
  const ContactSensing& sensing() const noexcept { return sensing_; }
  const StabilityAdaptation& stability() const noexcept { return stability_; }

 private:
  void note(WalkthroughEvent e) noexcept;
  void adapt_stability(const WalkthroughInput& in, WalkthroughOutput& out) noexcept;
  Status hold(WalkthroughOutput& out, Status s) noexcept;

  WalkthroughParams p_;
  ContactSensing sensing_;
  Admittance admittance_;
  Interlocks interlocks_;
  StabilityAdaptation stability_;
  motion::JointLimiter limiter_;
  JointVec q_cmd_;
  JointVec q_prev_;                // last measured q, for the velocity when the input has none
  model::CartesianBounds bounds_;  // eq. 3.1-3.2 at the last configuration where they were defined
  double time_ = 0.0;
  bool interlock_noted_ = false;
  std::array<EventRecord, kMaxEvents> events_{};
  std::size_t event_count_ = 0;
};

}  // namespace tandem::interaction
