#include "tandem/interaction/interlocks.hpp"

#include <cmath>

namespace tandem::interaction {

std::string_view to_string(InterlockTrip t) noexcept {
  switch (t) {
    case InterlockTrip::none:
      return "none";
    case InterlockTrip::enabling_released:
      return "enabling_released";
    case InterlockTrip::max_force:
      return "max_force";
    case InterlockTrip::force_without_motion:
      return "force_without_motion";
    case InterlockTrip::motion_without_force:
      return "motion_without_force";
    case InterlockTrip::max_torque:
      return "max_torque";
  }
  return "unknown";
}

Interlocks::Interlocks(const InterlockParams& p) : p_(p) { validate_params(p_, "InterlockParams"); }

void Interlocks::reset() noexcept {
  trip_ = InterlockTrip::none;
  latched_ = false;
  force_still_ = moving_unforced_ = 0;
  since_force_ = 0;
}

Status Interlocks::check(bool enabling, double force, double torque, double speed,
                         double dt) noexcept {
  if (latched_) return Status::fault;
  if (!std::isfinite(force) || !std::isfinite(torque) || !std::isfinite(speed)) {
    trip_ = InterlockTrip::max_force;  // an unreadable force is treated as too large
    latched_ = true;
    return Status::fault;
  }
  if (force > p_.max_contact_force || torque > p_.max_contact_torque) {
    // Named for what tripped: a long tool turns a moderate hand force into the torque limit.
    trip_ = force > p_.max_contact_force ? InterlockTrip::max_force : InterlockTrip::max_torque;
    latched_ = true;
    return Status::fault;
  }
  if (!enabling) {
    trip_ = InterlockTrip::enabling_released;
    force_still_ = moving_unforced_ = 0;
    return Status::limited;
  }
  if (trip_ == InterlockTrip::enabling_released) trip_ = InterlockTrip::none;
  const bool pushed = force > p_.coherence_force, moving = speed > p_.coherence_speed;
  // "No force": the admittance then decays to rest within a few M/D; motion after
  // coasting_time without any force is a runaway.
  since_force_ = force < p_.no_force ? since_force_ + dt : 0.0;
  force_still_ = (pushed && !moving) ? force_still_ + dt : 0.0;
  moving_unforced_ = (moving && since_force_ > p_.coasting_time) ? moving_unforced_ + dt : 0.0;
  if (force_still_ > p_.coherence_time) {
    trip_ = InterlockTrip::force_without_motion;
    latched_ = true;
  } else if (moving_unforced_ > p_.coherence_time) {
    trip_ = InterlockTrip::motion_without_force;
    latched_ = true;
  }
  return latched_ ? Status::fault : Status::ok;
}

}  // namespace tandem::interaction
