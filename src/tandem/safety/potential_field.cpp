#include "tandem/safety/potential_field.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tandem/model/capsule_distance.hpp"

namespace tandem::safety {

PotentialField::PotentialField(const PotentialFieldParams& p, const model::Kinematics& kin,
                               const std::vector<RobotCapsuleSpec>& extra)
    // The factorisation is sized here, in place: move-assigning a default-constructed LDLT read
    // its ComputationInfo before any compute() had set it (undefined behaviour, found by UBSan).
    : p_(p), dof_(kin.dof()), body_(kin, extra), ldlt_(kin.dof()) {
  validate_params(p_, "PotentialFieldParams");
  if (p_.task_rows != 3 && p_.task_rows != 6)
    throw ConfigError("PotentialFieldParams", "task_rows", std::to_string(p_.task_rows),
                      "3 (tip position) or 6 (position and orientation)");
  const auto& robot = kin.robot();
  alpha_ = capped_joint_limits(robot.acceleration_limits(), p_.max_joint_acceleration);
  beta_ = capped_joint_limits(robot.velocity_limits(), p_.max_joint_velocity);
  a_stop_ = capped_joint_limits(robot.acceleration_limits(), p_.stop_deceleration);
  H_.setZero(dof_, dof_);
  g_.setZero(dof_);
  reset(robot.home.size() == dof_ ? robot.home : JointVec(JointVec::Zero(dof_)));
}

void PotentialField::reset(const JointVec& q) {
  if (q.size() != dof_ || !q.allFinite())
    throw ConfigError("PotentialField", "reset.q", "size " + std::to_string(q.size()),
                      std::to_string(dof_) + " finite joint positions");
  last_q_ = q;
  last_qd_.setZero(dof_);
}

double PotentialField::repulsion(double clearance, double clearance_rate) const noexcept {
  const double d = std::max(clearance - p_.safety_distance, p_.min_distance);
  if (!(d < p_.influence_distance)) return 0.0;
  const double push = p_.gain * (1.0 / d - 1.0 / p_.influence_distance) / (d * d);
  return push + p_.damping * std::max(0.0, -clearance_rate);
}

void PotentialField::finish(const JointVec& q, const JointVec& qd, const JointVec& qdd,
                            PotentialFieldOutput& out) noexcept {
  const double dt = p_.period;
  out.qdd = qdd;
  out.qd_cmd = qd + qdd * dt;
  out.q_cmd = q + qd * dt + 0.5 * qdd * dt * dt;
  if (!out.q_cmd.allFinite() || !out.qd_cmd.allFinite()) {
    out.qdd.setZero(dof_);
    out.qd_cmd.setZero(dof_);
    out.q_cmd = last_q_;
    out.status = Status::fault;
  }
  last_q_ = out.q_cmd;
  last_qd_ = out.qd_cmd;
}

Status PotentialField::update(const SafetyFilterInput& in, PotentialFieldOutput& out) noexcept {
  out.capsules_in_field = 0;
  out.min_clearance = std::numeric_limits<double>::infinity();
  const bool state_ok =
      in.q.size() == dof_ && in.qd.size() == dof_ && in.q.allFinite() && in.qd.allFinite();
  const JointVec& q = state_ok ? in.q : last_q_;
  const JointVec& qd = state_ok ? in.qd : last_qd_;
  bool ok = state_ok && body_.update(q, qd) == Status::ok && in.human_known &&
            in.human != nullptr && in.human->usable_count() > 0 && in.xdd_des.allFinite();

  // Nominal: the unconstrained minimiser of the safety filter's objective.
  JointVec qdd_nom = JointVec::Zero(dof_);
  JointVec rep = JointVec::Zero(dof_);
  if (ok) {
    Vec6 e = Vec6::Zero();
    task_objective(body_, in.xdd_des, qd, p_.task_rows, p_.orientation_weight, p_.regularization,
                   p_.null_space_damping, H_, g_, e);
    ldlt_.compute(H_);
    qdd_nom = ldlt_.solve(g_);
    qdd_nom = -qdd_nom;
    // Khatib's field at each robot capsule's point nearest the person, mapped by J_pᵀ.
    for (int k = 0; k < body_.size() && ok; ++k) {
      const RobotCapsule& rc = body_.capsule(k);
      double best = std::numeric_limits<double>::infinity();
      model::CapsuleDistance cd;
      int part = -1;
      for (int j = 0; j < model::kBodyParts; ++j) {
        const model::BodyCapsule& b = in.human->parts[static_cast<std::size_t>(j)];
        if (!b.usable) continue;
        const model::CapsuleDistance c = model::capsule_distance(rc.capsule, b.capsule);
        if (!std::isfinite(c.distance)) {
          ok = false;
          break;
        }
        if (c.distance < best) {
          best = c.distance;
          cd = c;
          part = j;
        }
      }
      if (!ok || part < 0) continue;
      out.min_clearance = std::min(out.min_clearance, best);
      const model::BodyCapsule& b = in.human->parts[static_cast<std::size_t>(part)];
      const Vec3 v_rel = body_.point_velocity(rc.link, cd.point_1) - b.velocity(cd.t);
      const double a = repulsion(best, cd.normal.dot(v_rel));
      if (!std::isfinite(a)) {
        ok = false;
        break;
      }
      if (a <= 0.0) continue;
      ++out.capsules_in_field;
      Jacobian3 Jp;
      body_.point_jacobian(rc.link, cd.point_1, Jp);
      rep.noalias() += Jp.transpose() * (a * cd.normal);
    }
  }
  if (!ok) {
    // Unknown person or bad input: the same path-preserving stop as the safety filter.
    double t_stop = 0.0;
    for (int j = 0; j < dof_; ++j) t_stop = std::max(t_stop, std::abs(qd[j]) / a_stop_[j]);
    JointVec qd_next = qd;
    if (t_stop <= p_.period) {
      qd_next.setZero(dof_);
    } else {
      qd_next *= 1.0 - p_.period / t_stop;
    }
    out.qdd_nominal = qdd_nom;
    out.status = Status::invalid_input;
    finish(q, qd, (qd_next - qd) / p_.period, out);
    return out.status;
  }
  out.qdd_nominal = qdd_nom;
  JointVec qdd = qdd_nom + rep;
  bool clamped = false;
  const double dt = p_.period;
  for (int j = 0; j < dof_; ++j) {
    double lo = std::max(-alpha_[j], (-beta_[j] - qd[j]) / dt);
    double hi = std::min(alpha_[j], (beta_[j] - qd[j]) / dt);
    if (lo > hi) {  // |q̇_j| > β_j already: decelerate (as the safety filter)
      lo = qd[j] > 0.0 ? -alpha_[j] : 0.5 * alpha_[j];
      hi = qd[j] > 0.0 ? -0.5 * alpha_[j] : alpha_[j];
    }
    const double c = std::clamp(qdd[j], lo, hi);
    clamped = clamped || c != qdd[j];
    qdd[j] = c;
  }
  out.status = (clamped || out.capsules_in_field > 0) ? Status::limited : Status::ok;
  finish(q, qd, qdd, out);
  return out.status;
}

}  // namespace tandem::safety
