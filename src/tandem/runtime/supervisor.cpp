#include "tandem/runtime/supervisor.hpp"

#include <cmath>
#include <string>

#include "tandem/core/config.hpp"

namespace tandem::runtime {

const char* to_string(SupervisorMode m) noexcept {
  switch (m) {
    case SupervisorMode::ok:
      return "ok";
    case SupervisorMode::holding:
      return "holding";
    case SupervisorMode::stopped:
      return "stopped";
  }
  return "unknown";
}

Supervisor::Supervisor(const SupervisorParams& p) : p_(p) {
  const Eigen::Index n = p_.velocity_limit.size();
  if (n < 1)
    throw ConfigError("SupervisorParams", "velocity_limit", "empty", "one limit per joint");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(p_.velocity_limit[i] > 0.0) || !std::isfinite(p_.velocity_limit[i]))
      throw ConfigError("SupervisorParams", "velocity_limit[" + std::to_string(i) + "]",
                        std::to_string(p_.velocity_limit[i]), "finite and > 0 rad/s");
  if (p_.late_reads_to_fault < 1)
    throw ConfigError("SupervisorParams", "late_reads_to_fault",
                      std::to_string(p_.late_reads_to_fault), ">= 1 read");
  held_ = sent_ = JointVec::Zero(n);
}

void Supervisor::log_edges(const Cycle& c, std::uint32_t before, std::uint32_t now) noexcept {
  if (c.events == nullptr) return;
  const std::uint32_t started = now & ~before, cleared = before & ~now;
  for (unsigned i = 1; i <= static_cast<unsigned>(DriverFault::protocol_error); ++i) {
    const auto f = static_cast<DriverFault>(i);
    if (started & bit(f)) c.events->add(c.time, "fault_start", to_string(f));
    if (cleared & bit(f)) c.events->add(c.time, "fault_clear", to_string(f));
  }
}

void Supervisor::update(Cycle& c) noexcept {
  const DriverMeasurement* m = c.measurement;
  // Before any good read, hold what the executor starts with (its q_expected), so a stage's
  // q_set never reaches the driver unchecked while reads fail from the start.
  if (!initialised_ && !seeded_ && c.command != nullptr &&
      c.command->q_set.size() == p_.velocity_limit.size() && c.command->q_set.allFinite()) {
    held_ = sent_ = c.command->q_set;
    seeded_ = true;
  }

  // A lost or late packet that still brought fresh data is used; only a run of them faults
  // (one late packet on a busy network must not demand a re-enable).
  const bool fresh = m != nullptr && c.read_status == Status::invalid_input;
  const bool late_fresh =
      fresh && (c.fault == DriverFault::lost_packet || c.fault == DriverFault::late_packet);
  const bool stamp_restart = fresh && c.fault == DriverFault::stale_stamp;
  if (late_fresh) {
    ++late_reads_;
    if (late_in_row_++ == 0 && c.events != nullptr)
      c.events->add(c.time, "packet_late_start", to_string(c.fault));
  } else if (c.read_status == Status::ok) {
    late_in_row_ = 0;
  }
  const bool read_ok =
      m != nullptr && (c.read_status == Status::ok ||
                       (late_fresh && late_in_row_ <= p_.late_reads_to_fault));
  // The controller restarted its clock: a fault episode, and its stamps count from here on.
  if (stamp_restart) last_stamp_ns_ = m->stamp_ns, have_stamp_ = true;

  // A failed read names its fault; one that names none is still a fault of the protocol.
  driver_faults_ = 0;
  if (!read_ok)
    driver_faults_ = bit(c.fault == DriverFault::none ? DriverFault::protocol_error : c.fault);

  // What the measurement says; unknown while reads fail, so kept from the last good read.
  if (read_ok) {
    std::uint32_t f = 0;
    if (!m->estop_ok) f |= bit(DriverFault::estop);
    if (m->q.size() != p_.velocity_limit.size() || m->qd.size() != m->q.size() ||
        !m->q.allFinite() || !m->qd.allFinite())
      f |= bit(DriverFault::invalid_value);
    if (have_stamp_ && m->stamp_ns <= last_stamp_ns_)
      f |= bit(DriverFault::stale_stamp);
    else
      last_stamp_ns_ = m->stamp_ns, have_stamp_ = true;
    if (!m->enabling && enabling_required_) f |= bit(DriverFault::enabling_released);
    measured_faults_ = f;
  }
  const bool was_released = switch_released_;
  if (read_ok) switch_released_ = !m->enabling;

  const std::uint32_t before = active_;
  active_ = driver_faults_ | measured_faults_;
  log_edges(c, before, active_);

  // Re-enabling: any fault demands it; only a press of the switch with nothing else wrong
  // gives it (a switch held through a fault is not a decision of the operator's).
  const std::uint32_t enabling = bit(DriverFault::enabling_released);
  if (active_ != 0) must_reenable_ = true;
  // Guiding: the release was a fault that has now cleared. Autonomous: the switch itself.
  const bool pressed = enabling_required_ ? (before & enabling) && !(active_ & enabling)
                                          : was_released && !switch_released_;
  if (must_reenable_ && pressed && active_ == 0) {
    must_reenable_ = false;
    if (c.events != nullptr) c.events->add(c.time, "supervisor_resume", "re-enabled");
  }
  // The start of autonomous motion is the operator's command: refused while a fault is active.
  if (start_requested_) {
    start_requested_ = false;
    if (must_reenable_ && active_ == 0) {
      must_reenable_ = false;
      if (c.events != nullptr) c.events->add(c.time, "supervisor_resume", "autonomous_start");
    }
  }

  if (!initialised_ && read_ok && !(active_ & bit(DriverFault::invalid_value))) {
    held_ = m->q;  // the robot's pose is the first good command
    if (!seeded_) sent_ = m->q;  // else output_stage walks there from what was sent
    initialised_ = true;
  }

  if (active_ & (bit(DriverFault::estop) | bit(DriverFault::timeout)))
    mode_ = SupervisorMode::stopped;
  else if (active_ != 0 || must_reenable_ || !initialised_)
    mode_ = SupervisorMode::holding;
  else
    mode_ = SupervisorMode::ok;
  if (mode_ != SupervisorMode::ok) ++periods_not_ok_;

  if (c.command != nullptr) {
    c.command->stop = mode_ == SupervisorMode::stopped;
    if ((initialised_ || seeded_) && mode_ != SupervisorMode::ok) c.command->q_set = held_;
  }
}

void Supervisor::enforce(Cycle& c) noexcept {
  if (c.command == nullptr || !(initialised_ || seeded_)) return;
  DriverCommand& cmd = *c.command;
  const bool ok = mode_ == SupervisorMode::ok;
  JointVec target = held_;
  if (ok && cmd.q_set.size() == sent_.size() && cmd.q_set.allFinite())
    target = cmd.q_set;
  else if (ok)
    target = sent_;  // a stage produced garbage: stay where we are

  // Never more than one period at the velocity limit per joint (resuming, or a stage's step).
  const JointVec max_step = p_.velocity_limit * c.period;
  const JointVec step = (target - sent_).cwiseMax(-max_step).cwiseMin(max_step);
  sent_ += step;
  cmd.q_set = sent_;
  if (ok) held_ = sent_;
  cmd.stop = mode_ == SupervisorMode::stopped || cmd.stop;
}

}  // namespace tandem::runtime
