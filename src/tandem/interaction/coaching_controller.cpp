#include "tandem/interaction/coaching_controller.hpp"

#include "tandem/core/so3.hpp"

namespace tandem::interaction {

CoachingController::CoachingController(const model::RobotDescription& robot,
                                       const model::ToolDescription& tool,
                                       const CoachingControllerParams& p)
    : p_(p),
      sensing_(robot, tool, p.sensing),
      coaching_(p.coaching),
      limiter_(robot, p.limit_margin),
      q_cmd_(robot.home) {
  validate_params(p_, "CoachingControllerParams");
}

void CoachingController::note(WalkthroughEvent e) noexcept {
  if (event_count_ < kMaxEvents) events_[event_count_] = {time_, e};
  ++event_count_;
}

Status CoachingController::reset(const JointVec& q, const Wrench& ft_at_rest) noexcept {
  if (q.size() != q_cmd_.size() || !q.allFinite()) return Status::invalid_input;
  q_cmd_ = q;
  limiter_.reset(q);
  sensing_.reset(q);
  coaching_.reset(sensing_.kinematics().fk(q));
  time_ = 0.0;
  return sensing_.zero(q, ft_at_rest);
}

Status CoachingController::hold(CoachingOutput& out, Status s) noexcept {
  coaching_.sync(sensing_.kinematics().fk(q_cmd_), Vec6::Zero());
  coaching_.halt();
  limiter_.reset(q_cmd_);
  out.q_command = q_cmd_;
  out.coaching.admittance = coaching_.state();
  out.coaching.phase = coaching_.phase();
  out.coaching.events = {};
  out.coaching.braking = false;
  out.coaching.stiffness = coaching_.stiffness().stiffness();
  coaching_.stiffness().current(out.coaching.tank);
  out.status = s;
  return s;
}

Status CoachingController::update(const CoachingInput& in, CoachingOutput& out) noexcept {
  if (!(in.dt >= 1e-5 && in.dt <= 1.0)) {
    note(WalkthroughEvent::bad_period);
    return hold(out, Status::invalid_input);
  }
  time_ += in.dt;
  const bool q_ok = in.q.size() == q_cmd_.size() && in.q.allFinite();
  const Status sense = sensing_.update(in.q, in.ft, in.ft_valid, in.dt, out.sensing);
  WalkthroughEvent fault = WalkthroughEvent::bad_wrench;
  if (sensing_fault(q_ok, in.ft, in.ft_valid, out.sensing, sense, fault)) {
    note(fault);
    return hold(out, Status::fault);
  }
  // Without the enabling switch the hand is not guiding: no wrench reaches the admittance.
  const Vec6 wrench = in.enabling ? Vec6(out.sensing.wrench_tcp_W) : Vec6::Zero();
  const CoachingAdmittanceInput ci{wrench, in.reference, in.on_retained_path, in.dt};
  Status s = coaching_.update(ci, out.coaching);
  if (s == Status::invalid_input) return hold(out, s);  // a bad reference

  const model::IkResult ik = sensing_.kinematics().ik(out.coaching.admittance.setpoint, q_cmd_);
  JointVec q_next = q_cmd_;
  if (ik.status == Status::ok) {
    q_next = ik.q;
  } else {
    note(WalkthroughEvent::ik_failed);
    s = Status::limited;
  }
  const Status lim = limiter_.apply(q_next, in.dt);
  if (lim != Status::ok || ik.status != Status::ok) {
    // The robot cannot follow: continue from what is actually commanded (no wind-up).
    const Pose X = sensing_.kinematics().fk(q_next);
    const Pose X_prev = sensing_.kinematics().fk(q_cmd_);
    Vec6 v;
    v.head<3>() = (X.position - X_prev.position) / in.dt;
    v.tail<3>() = angular_velocity_between(X_prev.orientation, X.orientation, in.dt);
    coaching_.sync(X, v);
    out.coaching.admittance = coaching_.state();
    s = worst(s, Status::limited);
  }
  q_cmd_ = q_next;
  out.q_command = q_cmd_;
  out.status = s;
  return s;
}

}  // namespace tandem::interaction
