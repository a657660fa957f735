#include "tandem/interaction/coaching_admittance.hpp"

#include <cmath>

namespace tandem::interaction {

CoachingAdmittance::CoachingAdmittance(const CoachingAdmittanceParams& p)
    : p_(p), admittance_(p.admittance), stiffness_(p.stiffness), machine_(p.detection) {
  validate_params(p_, "CoachingAdmittanceParams");
  reset(Pose{});
}

void CoachingAdmittance::reset(const Pose& start) noexcept {
  admittance_.reset(start);
  admittance_.set_inertia_damping(p_.admittance.inertia, p_.admittance.damping);
  stiffness_.reset();
  admittance_.set_stiffness(stiffness_.stiffness());
  machine_.reset();
  braking_ = false;
  release_pose_ = start;
  release_velocity_.setZero();
  corrections_ = 0;
}

Status CoachingAdmittance::update(const CoachingAdmittanceInput& in,
                                  CoachingAdmittanceOutput& out) noexcept {
  const CoachingReference& r = in.reference;
  const bool bad = !in.wrench_W.allFinite() || !std::isfinite(in.dt) || !(in.dt > 0.0) ||
                   !r.pose.position.allFinite() || !r.pose.orientation.coeffs().allFinite() ||
                   std::abs(r.pose.orientation.norm() - 1.0) > 1e-6 || !r.velocity.allFinite() ||
                   !r.acceleration.allFinite();
  if (bad) {
    admittance_.halt();
    out.admittance = admittance_.state();
    out.phase = machine_.phase();
    out.events = {};
    out.braking = false;
    out.dissipated_power = 0.0;
    out.stiffness = stiffness_.stiffness();
    out.damping = p_.admittance.damping;
    stiffness_.current(out.tank);
    out.release_pose = release_pose_;
    out.release_velocity = release_velocity_;
    return Status::invalid_input;
  }
  const CoachingPhase phase = machine_.phase();
  const bool correcting = phase == CoachingPhase::correcting;
  // Correcting: no feed-forward, the robot is a free mass-damper under the operator's hand.
  if (correcting)
    admittance_.set_reference(r.pose, Vec6::Zero(), Vec6::Zero());
  else
    admittance_.set_reference(r.pose, r.velocity, r.acceleration);
  const Vec6 v_ff = correcting ? Vec6::Zero() : r.velocity;

  // Braking damper, eq. 4.29, on the speed at the start of the period.
  const double speed = admittance_.state().velocity.head<3>().norm();
  if (!p_.braking.enabled)
    braking_ = false;
  else if (correcting)
    braking_ = speed > p_.braking.speed_threshold;
  else if (phase == CoachingPhase::rejoining)
    braking_ = !stiffness_.at_nominal();  // kept until the stiffness is back (sec. 4.6.1)
  else
    braking_ = false;
  const Vec6 damping =
      braking_ ? Vec6(p_.admittance.damping + p_.braking.damping) : p_.admittance.damping;
  admittance_.set_inertia_damping(p_.admittance.inertia, damping);
  out.stiffness = stiffness_.stiffness();
  admittance_.set_stiffness(out.stiffness);

  Status s = admittance_.update(in.wrench_W, in.dt, out.admittance);
  // Power the dampers dissipated: (v − v_ff)ᵀ (D + B) (v − v_ff), disabled axes excluded.
  Vec6 u = out.admittance.velocity - v_ff;
  for (int j = 0; j < 6; ++j)
    if (p_.admittance.axes_enabled[j] < 0.5) u[j] = 0.0;
  const double p_d = u.dot(damping.cwiseProduct(u));
  out.error = admittance_.error();
  for (int j = 0; j < 6; ++j)
    if (p_.admittance.axes_enabled[j] < 0.5) out.error[j] = 0.0;  // no spring acts there
  const Status ks = stiffness_.update(out.error, p_d, in.dt, out.tank);
  s = worst(s, ks);

  machine_.update(in.wrench_W, stiffness_.at_nominal(), in.on_retained_path, in.dt, out.events);
  if (out.events.grasped) {
    stiffness_.soften(out.error);
    ++corrections_;
  }
  if (out.events.released) {
    stiffness_.begin_stiffening();
    release_pose_ = out.admittance.setpoint;
    release_velocity_ = out.admittance.velocity;
  }
  if (out.events.grasped || out.events.released) stiffness_.report_now(out.tank);
  out.phase = machine_.phase();
  out.damping = damping;
  out.braking = braking_;
  out.dissipated_power = p_d;
  out.release_pose = release_pose_;
  out.release_velocity = release_velocity_;
  return s;
}

}  // namespace tandem::interaction
