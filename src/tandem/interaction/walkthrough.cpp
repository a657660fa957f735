#include "tandem/interaction/walkthrough.hpp"

#include "tandem/core/so3.hpp"

namespace tandem::interaction {

namespace {
/// Energy (J) the sync of the admittance from its own velocity v_a to the commanded v_s puts into
/// the loop outside the port (docs/energy-tank-and-index.md, "Discrete passivity"): the storage
/// ½ vᵀ M v changes by ½ (v_s − v_a)ᵀ M (v_s + v_a) while the port sees Fᵀ(v_s − v_a) Δt more, and
/// the tank will store the next period's P_D at v_s instead of v_a.
double sync_injection(const AdmittanceParams& p, const Vec6& v_a, const Vec6& v_s, const Vec6& F,
                      double dt) noexcept {
  const Vec6 dv = v_s - v_a, sum = v_s + v_a;
  return 0.5 * dv.dot(p.inertia.cwiseProduct(sum)) - F.dot(dv) * dt + dv.dot(p.damping.cwiseProduct(sum)) * dt;
}
}  // namespace

std::string_view to_string(WalkthroughEvent e) noexcept {
  switch (e) {
    case WalkthroughEvent::bad_joint_state:
      return "bad_joint_state";
    case WalkthroughEvent::bad_wrench:
      return "bad_wrench";
    case WalkthroughEvent::saturated_wrench:
      return "saturated_wrench";
    case WalkthroughEvent::pose_jump:
      return "pose_jump";
    case WalkthroughEvent::lost_packet:
      return "lost_packet";
    case WalkthroughEvent::interlock:
      return "interlock";
    case WalkthroughEvent::ik_failed:
      return "ik_failed";
    case WalkthroughEvent::bad_period:
      return "bad_period";
  }
  return "unknown";
}

WalkthroughController::WalkthroughController(const model::RobotDescription& robot,
                                             const model::ToolDescription& tool,
                                             const WalkthroughParams& p)
    : p_(p),
      sensing_(robot, tool, p.sensing),
      admittance_(p.admittance),
      interlocks_(p.interlocks),
      stability_(p.stability, p.admittance.inertia, p.admittance.damping),
      limiter_(robot, p.limit_margin),
      q_cmd_(robot.home),
      q_prev_(robot.home) {
  validate_params(p_, "WalkthroughParams");
}

void WalkthroughController::note(WalkthroughEvent e) noexcept {
  if (event_count_ < kMaxEvents) events_[event_count_] = {time_, e};
  ++event_count_;
}

Status WalkthroughController::reset(const JointVec& q, const Wrench& ft_at_rest) noexcept {
  if (q.size() != q_cmd_.size() || !q.allFinite()) return Status::invalid_input;
  q_cmd_ = q;
  q_prev_ = q;
  limiter_.reset(q);
  stability_.reset();
  sensing_.kinematics().cartesian_bounds(q, JointVec::Zero(q.size()), bounds_);
  admittance_.set_inertia_damping(p_.admittance.inertia, p_.admittance.damping);
  sensing_.reset(q);
  interlocks_.reset();
  admittance_.reset(sensing_.kinematics().fk(q));
  time_ = 0.0;
  return sensing_.zero(q, ft_at_rest);
}

Status WalkthroughController::rezero(const JointVec& q, const Wrench& ft) noexcept {
  // Only at rest: the pseudo-gravity term of eq. (2.7) assumes a static tool.
  const auto& m = sensing_.sensor_motion();
  if (m.velocity.norm() > 1e-3 || m.angular_velocity.norm() > 1e-2) return Status::invalid_input;
  return sensing_.zero(q, ft);
}

void WalkthroughController::clear_fault() noexcept {
  interlocks_.reset();
  interlock_noted_ = false;
}

Status WalkthroughController::hold(WalkthroughOutput& out, Status s) noexcept {
  // Hold the last set-point; the admittance restarts from it at rest.
  admittance_.sync(sensing_.kinematics().fk(q_cmd_), Vec6::Zero());
  admittance_.halt();
  limiter_.reset(q_cmd_);  // resume from rest, not from the velocity before the hold
  out.q_command = q_cmd_;
  out.admittance = admittance_.state();
  stability_.current(out.stability);
  out.guiding = false;
  out.status = s;
  return s;
}

void WalkthroughController::adapt_stability(const WalkthroughInput& in,
                                            WalkthroughOutput& out) noexcept {
  // Measured TCP motion from the estimated sensor-frame motion (rigid body, r = p_T - p_S).
  const auto& sm = out.sensing.sensor;
  const Vec3 r = out.sensing.X_WT.position - out.sensing.X_WS.position;
  const Vec3& w = sm.angular_velocity;
  StabilityInput si;
  si.measured_velocity << sm.velocity + w.cross(r), w;
  si.measured_acceleration << sm.acceleration + sm.angular_acceleration.cross(r) +
                                  w.cross(w.cross(r)),
      sm.angular_acceleration;
  // ψ compares with the set-point the robot was asked to follow, i.e. the admittance's state.
  const AdmittanceState& a = admittance_.state();
  si.setpoint_velocity = a.velocity;
  si.setpoint_acceleration = a.acceleration;
  JointVec qd = in.qd;
  if (qd.size() != in.q.size() || !qd.allFinite()) qd = (in.q - q_prev_) / in.dt;
  q_prev_ = in.q;
  model::CartesianBounds bounds;
  if (sensing_.kinematics().cartesian_bounds(in.q, qd, bounds) == Status::ok) bounds_ = bounds;
  si.velocity_bound = bounds_.velocity;
  si.acceleration_bound = bounds_.acceleration;
  si.contact_wrench = out.sensing.wrench_tcp_W;
  si.axes_enabled = p_.admittance.axes_enabled;
  si.dt = in.dt;
  if (stability_.update(si, out.stability) == Status::ok)
    admittance_.set_inertia_damping(out.stability.inertia, out.stability.damping);
}

bool sensing_fault(bool q_ok, const Wrench& ft, bool ft_valid, const ContactReading& sensing,
                   Status sense, WalkthroughEvent& event) noexcept {
  if (!q_ok)
    event = WalkthroughEvent::bad_joint_state;
  else if (!ft_valid)
    event = WalkthroughEvent::lost_packet;
  else if (!ft.force.allFinite() || !ft.torque.allFinite())
    event = WalkthroughEvent::bad_wrench;
  else if (sensing.estimator_status == Status::fault)
    event = WalkthroughEvent::pose_jump;
  else if (sensing.compensation_status == Status::fault)
    event = WalkthroughEvent::saturated_wrench;
  else if (sense != Status::ok)
    event = WalkthroughEvent::bad_wrench;
  else
    return false;
  return true;
}

Status WalkthroughController::update(const WalkthroughInput& in, WalkthroughOutput& out) noexcept {
  out.trip = interlocks_.trip();
  // A period outside [10 µs, 1 s] is a broken clock, not a control period.
  if (!(in.dt >= 1e-5 && in.dt <= 1.0)) {
    note(WalkthroughEvent::bad_period);
    return hold(out, Status::invalid_input);
  }
  time_ += in.dt;
  const bool q_ok = in.q.size() == q_cmd_.size() && in.q.allFinite();
  // A bad joint reading is not a measurement: the filter then only predicts.
  const Status sense = sensing_.update(in.q, in.ft, in.ft_valid, in.dt, out.sensing);
  WalkthroughEvent fault = WalkthroughEvent::bad_wrench;
  if (sensing_fault(q_ok, in.ft, in.ft_valid, out.sensing, sense, fault)) {
    note(fault);
    return hold(out, Status::fault);
  }

  const Vec6& F = out.sensing.wrench_tcp_W;
  // TCP speed from the sensor frame's motion: v_T = v_S + w x (p_T - p_S).
  const auto& sm = out.sensing.sensor;
  const double speed = (sm.velocity + sm.angular_velocity.cross(out.sensing.X_WT.position -
                                                                out.sensing.X_WS.position))
                           .norm();
  const Status lock =
      interlocks_.check(in.enabling, F.head<3>().norm(), F.tail<3>().norm(), speed, in.dt);
  out.trip = interlocks_.trip();
  if (lock == Status::fault) {
    if (interlocks_.latched() && !interlock_noted_) {  // once per trip
      note(WalkthroughEvent::interlock);
      interlock_noted_ = true;
    }
    return hold(out, Status::fault);
  }
  if (lock == Status::limited)
    return hold(out, Status::ok);  // enabling released: hold, not a fault

  adapt_stability(in, out);
  Status s = admittance_.update(F, in.dt, out.admittance);
  const model::IkResult ik = sensing_.kinematics().ik(out.admittance.setpoint, q_cmd_);
  JointVec q_next = q_cmd_;
  if (ik.status == Status::ok) {
    q_next = ik.q;
  } else {
    note(WalkthroughEvent::ik_failed);
    s = Status::limited;
  }
  const Status lim = limiter_.apply(q_next, in.dt);
  if (lim != Status::ok || ik.status != Status::ok) {
    // The robot cannot follow the admittance: continue from what is actually commanded.
    const Pose X = sensing_.kinematics().fk(q_next);
    const Pose X_prev = sensing_.kinematics().fk(q_cmd_);
    Vec6 v;
    v.head<3>() = (X.position - X_prev.position) / in.dt;
    v.tail<3>() = angular_velocity_between(X_prev.orientation, X.orientation, in.dt);
    // Passive method: the tank pays what the sync injects (it removes energy as often: then
    // nothing is refunded). Without a tank the sync is not passive (eq. 3.24 then fails).
    const double injected = sync_injection(admittance_.params(), out.admittance.velocity,
                                           v.cwiseProduct(p_.admittance.axes_enabled), F, in.dt);
    admittance_.sync(X, v);
    out.admittance = admittance_.state();
    if (injected > 0.0) stability_.charge(injected, out.stability);
    s = worst(s, Status::limited);
  }
  q_cmd_ = q_next;
  out.q_command = q_cmd_;
  out.guiding = true;
  out.status = s;
  return s;
}

}  // namespace tandem::interaction
