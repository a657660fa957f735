#include "tandem/safety/safety_filter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace tandem::safety {

std::string_view to_string(SafetyMode m) noexcept {
  switch (m) {
    case SafetyMode::nominal:
      return "nominal";
    case SafetyMode::constrained:
      return "constrained";
    case SafetyMode::fallback:
      return "fallback";
    case SafetyMode::stopping:
      return "stopping";
  }
  return "?";
}

namespace {

QpSolverParams qp_params(int n, int m, int iterations) {
  QpSolverParams q;
  q.max_variables = n;
  q.max_constraints = m;
  q.max_iterations = iterations;
  return q;
}

/// μ of the damped pseudo-inverse of the null-space projector (m²).
constexpr double kPinvDamping = 1e-10;

/// Active row: slack below a tolerance relative to the row's size.
bool is_active(double slack, double d) noexcept { return slack <= 1e-8 * (1.0 + std::abs(d)); }

}  // namespace

void task_objective(const RobotBody& body, const Vec6& xdd_des, const JointVec& qd, int task_rows,
                    double orientation_weight, double regularization, double null_space_damping,
                    Eigen::MatrixXd& H, Eigen::VectorXd& g, Vec6& e) noexcept {
  const int nt = task_rows == 6 ? 6 : 3;
  const Jacobian6& J = body.tip_jacobian();
  e = xdd_des - body.tip_bias_acceleration();  // ẍ_des − J̇ q̇
  Vec6 w = Vec6::Ones();
  w.tail<3>().setConstant(orientation_weight * orientation_weight);
  H.setZero();
  g.setZero();
  for (int r = 0; r < nt; ++r) {
    H.noalias() += w[r] * J.row(r).transpose() * J.row(r);
    g.noalias() -= (w[r] * e[r]) * J.row(r).transpose();
  }
  H.diagonal().array() += regularization;
  // −λ q̈₀ with q̈₀ = −k_null N q̇, N = I − J⁺J the projector on the task's null space (the
  // damping must not brake the task itself). J⁺ = Jᵀ(JJᵀ + μI)⁻¹, μ tiny (singularities).
  JointVec qd_null = qd;
  if (nt == 3) {
    const Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJoints> Jp = J.topRows<3>();
    Mat3 JJt = Jp * Jp.transpose();
    JJt.diagonal().array() += kPinvDamping;
    qd_null.noalias() -= Jp.transpose() * JJt.ldlt().solve(Jp * qd);
  } else {
    Mat6 JJt = J * J.transpose();
    JJt.diagonal().array() += kPinvDamping;
    qd_null.noalias() -= J.transpose() * JJt.ldlt().solve(J * qd);
  }
  g.noalias() += (regularization * null_space_damping) * qd_null;
}

SafetyFilter::SafetyFilter(const SafetyFilterParams& p, const model::Kinematics& kin,
                           const std::vector<RobotCapsuleSpec>& extra)
    : p_(p),
      dof_(kin.dof()),
      body_(kin, extra),
      barriers_(p.barriers, body_.size(), kin.dof()),
      qp_(qp_params(kin.dof(), body_.size() * p.barriers.capsules_per_link + 2 * kin.dof(),
                    p.qp_max_iterations)),
      qp_relaxed_(qp_params(kin.dof() + 1, body_.size() * p.barriers.capsules_per_link + 2 * kin.dof() + 1,
                            p.qp_max_iterations)),
      max_rows_(body_.size() * p.barriers.capsules_per_link + 2 * kin.dof()) {
  validate_params(p_, "SafetyFilterParams");
  if (p_.task_rows != 3 && p_.task_rows != 6)
    throw ConfigError("SafetyFilterParams", "task_rows", std::to_string(p_.task_rows),
                      "3 (tip position) or 6 (position and orientation)");
  if (body_.size() > kMaxRobotCapsules)
    throw ConfigError("SafetyFilter", "capsules", std::to_string(body_.size()),
                      "at most " + std::to_string(kMaxRobotCapsules) + " robot capsules");
  const auto& robot = kin.robot();
  alpha_ = capped_joint_limits(robot.acceleration_limits(), p_.max_joint_acceleration);
  beta_ = capped_joint_limits(robot.velocity_limits(), p_.max_joint_velocity);
  a_stop_ = capped_joint_limits(robot.acceleration_limits(), p_.stop_deceleration);
  lower_ = robot.lower_limits();
  upper_ = robot.upper_limits();
  H_.setZero(dof_, dof_);
  C_.setZero(max_rows_, dof_);
  g_.setZero(dof_);
  d_.setZero(max_rows_);
  x_.setZero(dof_);
  H2_.setZero(dof_ + 1, dof_ + 1);
  C2_.setZero(max_rows_ + 1, dof_ + 1);
  g2_.setZero(dof_ + 1);
  d2_.setZero(max_rows_ + 1);
  x2_.setZero(dof_ + 1);
  fallback_factor_ = std::pow(p_.fallback_scale, p_.period / p_.fallback_period);
  reset(robot.home.size() == dof_ ? robot.home : JointVec(JointVec::Zero(dof_)));
}

void SafetyFilter::reset(const JointVec& q) { reset(q, JointVec::Zero(q.size())); }

void SafetyFilter::reset(const JointVec& q, const JointVec& qd) {
  if (q.size() != dof_ || !q.allFinite())
    throw ConfigError("SafetyFilter", "reset.q", "size " + std::to_string(q.size()),
                      std::to_string(dof_) + " finite joint positions");
  if (qd.size() != dof_ || !qd.allFinite())
    throw ConfigError("SafetyFilter", "reset.qd", "size " + std::to_string(qd.size()),
                      std::to_string(dof_) + " finite joint velocities");
  last_q_ = q;
  last_qd_ = qd;
  consecutive_infeasible_ = 0;
  qp_.reset();
}

void SafetyFilter::command(const JointVec& q, const JointVec& qd, const JointVec& qdd,
                           SafetyFilterOutput& out) noexcept {
  const double dt = p_.period;
  out.qdd = qdd;
  out.qd_cmd = qd + qdd * dt;
  out.q_cmd = q + qd * dt + 0.5 * qdd * dt * dt;
  // The fallback and the stop do not see the range: never command past it (the robot would
  // stop there and the filter's model of it would no longer hold).
  for (int j = 0; j < dof_; ++j)
    if (lower_[j] < upper_[j] && (out.q_cmd[j] > upper_[j] || out.q_cmd[j] < lower_[j])) {
      out.q_cmd[j] = std::clamp(out.q_cmd[j], lower_[j], upper_[j]);
      out.qd_cmd[j] = 0.0;
    }
  if (!out.q_cmd.allFinite() || !out.qd_cmd.allFinite()) {
    // Cannot happen with finite inputs; never let a NaN out: hold the last command.
    out.qdd.setZero(dof_);
    out.qd_cmd.setZero(dof_);
    out.q_cmd = last_q_;
    out.mode = SafetyMode::stopping;
    out.status = Status::fault;
  }
  last_q_ = out.q_cmd;
  last_qd_ = out.qd_cmd;
}

void SafetyFilter::stop(const JointVec& q, const JointVec& qd, SafetyFilterOutput& out) noexcept {
  // Same-path stop: every joint scaled by one factor, the slowest-to-stop joint at its limit.
  double t_stop = 0.0;
  for (int j = 0; j < dof_; ++j) t_stop = std::max(t_stop, std::abs(qd[j]) / a_stop_[j]);
  JointVec qd_next = qd;
  if (t_stop <= p_.period || (qd.cwiseAbs().array() < p_.stop_velocity).all()) {
    qd_next.setZero(dof_);
  } else {
    qd_next *= 1.0 - p_.period / t_stop;
  }
  out.mode = SafetyMode::stopping;
  out.status = Status::invalid_input;
  command(q, qd, (qd_next - qd) / p_.period, out);
}

void SafetyFilter::fallback(const JointVec& q, const JointVec& qd,
                            SafetyFilterOutput& out) noexcept {
  // Thesis sec. 6.4.5: scale the last commanded velocity until the robot stops.
  JointVec qd_next = last_qd_ * fallback_factor_;
  if ((qd_next.cwiseAbs().array() < p_.stop_velocity).all()) qd_next.setZero(dof_);
  ++consecutive_infeasible_;
  out.consecutive_infeasible = consecutive_infeasible_;
  out.mode = SafetyMode::fallback;
  out.status = Status::infeasible;
  command(q, qd, (qd_next - qd) / p_.period, out);
}

JointVec capped_joint_limits(const JointVec& robot_limits, double cap) {
  JointVec out = robot_limits;
  for (int j = 0; j < out.size(); ++j) out[j] = robot_limits[j] > 0.0 ? std::min(cap, robot_limits[j]) : cap;
  return out;
}

bool SafetyFilter::relaxed_solve(int m, int first_bound) noexcept {
  // Variables [q̈; s]: barrier rows S q̈ − s ≤ bound, bound rows unchanged, −s ≤ 0.
  const int n = dof_;
  H2_.setZero();
  H2_.topLeftCorner(n, n) = H_;
  H2_(n, n) = 2.0 * p_.relaxation_weight;  // ½ xᵀ H x: w s²
  g2_.setZero();
  g2_.head(n) = g_;
  C2_.setZero();
  C2_.topLeftCorner(m, n) = C_.topRows(m);
  for (int i = 0; i < first_bound; ++i) C2_(i, n) = -1.0;
  C2_(m, n) = -1.0;
  d2_.head(m) = d_.head(m);
  d2_[m] = 0.0;
  const QpResult r = qp_relaxed_.solve(H2_, g2_, C2_.topRows(m + 1), d2_.head(m + 1), x2_);
  return r.status == Status::ok && x2_.allFinite();
}

void SafetyFilter::report(SafetyFilterOutput& out) const noexcept {
  out.capsules = body_.size();
  out.min_clearance = barriers_.min_clearance();
  for (int k = 0; k < body_.size(); ++k) {
    CapsuleReport& c = out.capsule[static_cast<std::size_t>(k)];
    c = CapsuleReport{};
    c.link = body_.capsule(k).link;
    c.human_part = barriers_.nearest_part(k);
    c.clearance = barriers_.clearance(k);
  }
  for (int r = 0; r < barriers_.rows(); ++r) {
    const BarrierRow& row = barriers_.row(r);
    CapsuleReport& c = out.capsule[static_cast<std::size_t>(row.body)];
    c.h = std::min(c.h, row.value.h);
  }
}

Status SafetyFilter::update(const SafetyFilterInput& in, SafetyFilterOutput& out) noexcept {
  out.rows = out.active_barriers = out.active_bounds = out.qp_iterations = 0;
  out.qp_status = Status::invalid_input;
  out.task_deviation = 0.0;
  out.consecutive_infeasible = consecutive_infeasible_;
  const bool state_ok =
      in.q.size() == dof_ && in.qd.size() == dof_ && in.q.allFinite() && in.qd.allFinite();
  // References: command() reads q, qd before it overwrites last_q_, last_qd_.
  const JointVec& q = state_ok ? in.q : last_q_;
  const JointVec& qd = state_ok ? in.qd : last_qd_;
  if (!state_ok || body_.update(q, qd) != Status::ok) {
    barriers_.clear();
    report(out);
    stop(q, qd, out);
    return out.status;
  }
  const bool human_ok =
      in.human_known && in.human != nullptr && barriers_.update(body_, *in.human) == Status::ok;
  if (!human_ok) barriers_.clear();
  report(out);
  if (!human_ok || !in.xdd_des.allFinite()) {
    stop(q, qd, out);
    return out.status;
  }

  // Objective of eq. (6.17) plus the regularisation: ½ q̈ᵀ H q̈ + gᵀ q̈.
  const int nt = p_.task_rows;
  const Jacobian6& J = body_.tip_jacobian();
  Vec6 e = Vec6::Zero();
  task_objective(body_, in.xdd_des, qd, nt, p_.orientation_weight, p_.regularization,
                 p_.null_space_damping, H_, g_, e);
  Vec6 w = Vec6::Ones();
  w.tail<3>().setConstant(p_.orientation_weight * p_.orientation_weight);

  // Barrier rows (eq. 6.14-6.16), then the bounds |q̈| ≤ α, |q̇ + q̈ Δt| ≤ β as one interval.
  int m = 0;
  for (int r = 0; r < barriers_.rows(); ++r, ++m) {
    const BarrierRow& row = barriers_.row(r);
    C_.row(m) = row.S.transpose();
    d_[m] = row.bound;
  }
  out.rows = barriers_.rows();
  const int first_bound = m;
  const double dt = p_.period;
  for (int j = 0; j < dof_; ++j) {
    double lo = std::max(-alpha_[j], (-beta_[j] - qd[j]) / dt);
    double hi = std::min(alpha_[j], (beta_[j] - qd[j]) / dt);
    if (lower_[j] < upper_[j]) {
      // The joint's range: the velocity towards a limit stays below what braking at α_j / 2
      // stops before it. Without this the command state ran past a limit the robot stops at
      // (wrist 1 of the UR5 at 2π, docs/prediction-closed-loop.md), and every barrier row was
      // then computed for an arm that was not there.
      const double a = 0.5 * alpha_[j];
      hi = std::min(hi, (std::sqrt(2.0 * a * std::max(0.0, upper_[j] - q[j])) - qd[j]) / dt);
      lo = std::max(lo, (-std::sqrt(2.0 * a * std::max(0.0, q[j] - lower_[j])) - qd[j]) / dt);
    }
    if (lo > hi) {  // |q̇_j| > β_j already: decelerate by at least α_j / 2
      if (qd[j] > 0.0) {
        lo = -alpha_[j];
        hi = -0.5 * alpha_[j];
      } else {
        lo = 0.5 * alpha_[j];
        hi = alpha_[j];
      }
    }
    C_.row(m).setZero();
    C_(m, j) = 1.0;
    d_[m++] = hi;
    C_.row(m).setZero();
    C_(m, j) = -1.0;
    d_[m++] = -lo;
  }

  const QpResult res = qp_.solve(H_, g_, C_.topRows(m), d_.head(m), x_);
  out.qp_status = res.status;
  out.qp_iterations = res.iterations;
  bool ok = res.status == Status::ok && x_.allFinite();
  if (ok) {
    // Independent check of the solution before it moves the robot.
    for (int i = 0; i < m && ok; ++i) {
      const double slack = d_[i] - C_.row(i).dot(x_);
      if (slack < -1e-6 * (1.0 + std::abs(d_[i]))) ok = false;
      if (is_active(slack, d_[i])) {
        if (i < first_bound) {
          ++out.active_barriers;
          out.capsule[static_cast<std::size_t>(barriers_.row(i).body)].active = true;
        } else {
          ++out.active_bounds;
        }
      }
    }
  }
  if (!ok) {
    out.active_barriers = out.active_bounds = 0;
    for (auto& c : out.capsule) c.active = false;
    if (res.status == Status::infeasible && p_.relaxation_weight > 0.0 && relaxed_solve(m, first_bound)) {
      ++consecutive_infeasible_;
      out.consecutive_infeasible = consecutive_infeasible_;
      out.mode = SafetyMode::fallback;
      out.status = Status::infeasible;
      command(q, qd, x2_.head(dof_), out);
      return out.status;
    }
    fallback(q, qd, out);
    return out.status;
  }
  consecutive_infeasible_ = 0;
  out.consecutive_infeasible = 0;
  const JointVec qdd = x_;
  double dev2 = 0.0;
  for (int r = 0; r < nt; ++r) {
    const double err = J.row(r).dot(qdd) - e[r];
    dev2 += w[r] * err * err;
  }
  out.task_deviation = std::sqrt(dev2);
  out.mode = out.active_barriers > 0 ? SafetyMode::constrained : SafetyMode::nominal;
  out.status = out.active_barriers > 0 ? Status::limited : Status::ok;
  command(q, qd, qdd, out);
  return out.status;
}

}  // namespace tandem::safety
