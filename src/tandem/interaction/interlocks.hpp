#pragma once
/// Safety interlocks of walk-through programming (thesis sec. 2.3.1): the enabling (dead-man)
/// input on the handle, a maximum contact force, and the force/motion coherence check — if the
/// perceived force is zero the motion must be null as well, and vice versa.

#include "tandem/core/config.hpp"
#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"

namespace tandem::interaction {

struct InterlockParams {
  double max_contact_force = 150.0;  ///< N: beyond this the robot stops (fault)
  double max_contact_torque = 20.0;  ///< N·m
  double coherence_force = 15.0;  ///< N: pushing this hard with no motion is "force without motion"
  double no_force = 0.5;          ///< N: below this (after the dead-band) there is "no force"
  double coherence_speed = 0.005;    ///< m/s: "there is motion" (measured TCP speed)
  double coherence_time = 0.3;       ///< s: how long an incoherence may last
  double coasting_time = 1.5;  ///< s after the last force during which motion without force is
                               ///< allowed (the admittance decays, M/D)

  template <class V>
  void visit(V& v) {
    v("max_contact_force", max_contact_force, Range::positive(), "N");
    v("max_contact_torque", max_contact_torque, Range::positive(), "N·m");
    v("coherence_force", coherence_force, Range::positive(), "N");
    v("no_force", no_force, Range::positive(), "N");
    v("coherence_speed", coherence_speed, Range::positive(), "m/s");
    v("coherence_time", coherence_time, Range::positive(), "s");
    v("coasting_time", coasting_time, Range::non_negative(), "s");
  }
};

/// Why the interlocks stopped the robot (none while all is well).
enum class InterlockTrip : std::uint8_t {
  none,
  enabling_released,
  max_force,
  force_without_motion,
  motion_without_force,
  max_torque,  ///< the contact torque about the TCP beyond max_contact_torque (force within its limit)
};
std::string_view to_string(InterlockTrip t) noexcept;

class Interlocks {
 public:
  explicit Interlocks(const InterlockParams& p);
  void reset() noexcept;
  /// One check per control period. `contact_force`/`torque` are the compensated contact
  /// wrench magnitudes, `speed` the measured TCP speed. Returns ok while guiding may go on,
  /// fault when a trip latched (max force, incoherence: stays until reset()), and `limited`
  /// while the enabling input is released (robot holds; guiding resumes when pressed again).
  Status check(bool enabling, double contact_force, double contact_torque, double speed,
               double dt) noexcept;
  InterlockTrip trip() const noexcept { return trip_; }
  bool latched() const noexcept { return latched_; }

 private:
  InterlockParams p_;
  InterlockTrip trip_ = InterlockTrip::none;
  bool latched_ = false;
  double force_still_ = 0, moving_unforced_ = 0, since_force_ = 0;
};

}  // namespace tandem::interaction
