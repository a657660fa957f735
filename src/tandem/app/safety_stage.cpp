#include "tandem/app/safety_stage.hpp"

#include "tandem/core/numbers.hpp"

namespace tandem::app {

SafetyMethod parse_safety_method(const std::string& name) {
  if (name == "cbf") return SafetyMethod::cbf;
  if (name == "ssm") return SafetyMethod::ssm;
  if (name == "potential_field") return SafetyMethod::potential_field;
  return SafetyMethod::none;
}

safety::SafetyFilterParams SafetyStage::filter_params(safety::SafetyFilterParams p,
                                                      SafetyMethod m) {
  // The baselines use the same QP without barrier rows: the same bounds and the same mapping
  // of the nominal acceleration to the joints, so only the safety behaviour differs.
  if (m != SafetyMethod::cbf) p.barriers.rows = false;
  return p;
}

safety::PotentialFieldParams SafetyStage::field_params(const SafetyScenario& s) {
  // One controller period and the same joint bounds for every method.
  safety::PotentialFieldParams p = s.potential_field;
  p.period = s.filter.period;
  p.max_joint_acceleration = s.filter.max_joint_acceleration;
  p.max_joint_velocity = s.filter.max_joint_velocity;
  p.safety_distance = s.filter.barriers.barrier.safety_distance;
  return p;
}

SafetyStage::SafetyStage(const SafetyScenario& s, SafetyMethod method, const model::Kinematics& kin,
                         const std::vector<safety::RobotCapsuleSpec>& tool,
                         const PickPlaceSource& source, runtime::Latest<TrackedPerson>& tracked,
                         const model::HumanBody& always_known, const JointVec& q0)
    : s_(s),
      method_(method),
      kin_(kin),
      source_(source),
      tracked_(tracked),
      always_known_(always_known),
      pd_(s.pd),
      filter_(filter_params(s.filter, method), kin, tool),
      ssm_body_(kin, tool),
      ssm_(s.ssm),
      field_(field_params(s), kin, tool) {
  filter_.reset(q0);
  field_.reset(q0);
  q_cmd_ = q0;
  qd_cmd_ = JointVec::Zero(kin.dof());
}

void SafetyStage::update(runtime::Cycle& c) noexcept {
  tracked_.read(person_);
  const bool known = person_.known && c.time - person_.time <= kMaxTrackedAge;
  // Nominal motion (eq. 6.21) from the command state.
  X_ = kin_.fk(q_cmd_);
  Jacobian6 J;
  kin_.jacobian(q_cmd_, J);
  const Vec6 twist = J * qd_cmd_;
  Vec6 xdd_des = Vec6::Zero();
  pd_.update(source_.reference(), X_, twist, xdd_des);

  speed_scale_ = 1.0;
  safety::SafetyFilterInput in;
  in.q = q_cmd_;
  in.qd = qd_cmd_;
  in.xdd_des = xdd_des;
  in.human = &person_.body;
  in.human_known = known;
  JointVec q_next, qd_next;
  clearance_est_ = kInf;
  if (method_ == SafetyMethod::potential_field) {
    field_.update(in, field_out_);
    if (field_out_.status == Status::invalid_input) ++counters_.stops;
    if (field_out_.capsules_in_field > 0) ++counters_.constrained;
    q_next = field_out_.q_cmd, qd_next = field_out_.qd_cmd,
    clearance_est_ = field_out_.min_clearance;
    mode_ = field_out_.status == Status::invalid_input ? safety::SafetyMode::stopping
                                                       : safety::SafetyMode::nominal;
  } else {
    if (method_ == SafetyMethod::ssm) {
      // SSM judges the robot's speed at the nominal (unscaled) motion: the joint velocity that
      // the path's full-rate velocity needs (damped least squares).
      const Eigen::Matrix3d JJt =
          J.topRows<3>() * J.topRows<3>().transpose() + 1e-4 * Eigen::Matrix3d::Identity();
      const JointVec qd_nominal =
          J.topRows<3>().transpose() * JJt.ldlt().solve(source_.point().velocity);
      ssm_body_.update(q_cmd_, qd_nominal);
      safety::SsmOutput so;
      ssm_.update(ssm_body_, known ? &person_.true_radii : nullptr, s_.filter.period, so);
      speed_scale_ = so.scale;
      if (so.zone != safety::SsmZone::green) ++counters_.constrained;
      clearance_est_ = so.separation;
      // Red: a protective stop (the filter's stop along the path); yellow: the path's rate
      // (PathRateGovernor) slows the reference.
      if (so.zone == safety::SsmZone::red && known) {
        in.human_known = false;
        ++counters_.protective_stops;
      }
    }
    if (method_ == SafetyMethod::none) {
      in.human = &always_known_;  // no rows use it; it only keeps the filter from stopping
      in.human_known = true;
    }
    filter_.update(in, out_);
    if (out_.mode == safety::SafetyMode::fallback) ++counters_.infeasible;
    if (out_.mode == safety::SafetyMode::stopping && !known) ++counters_.stops;
    if (method_ == SafetyMethod::cbf && out_.mode == safety::SafetyMode::constrained)
      ++counters_.constrained;
    q_next = out_.q_cmd, qd_next = out_.qd_cmd, mode_ = out_.mode;
    if (method_ != SafetyMethod::ssm) clearance_est_ = out_.min_clearance;
  }
  c.command->q_set = q_next;
  q_cmd_ = q_next;
  qd_cmd_ = qd_next;
}

}  // namespace tandem::app
