#include "tandem/sim/cell.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "tandem/model/mjcf.hpp"
#include "tandem/sim/mjcf_string_loader.hpp"

namespace tandem::sim {

namespace {

int require_id(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("generated MuJoCo model lacks " + name);
  return id;
}

Vec3 vec3_at(const mjtNum* p) { return {p[0], p[1], p[2]}; }

Quat quat_from_mat(const mjtNum* R) {
  Mat3 M;
  M << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
  return Quat(M).normalized();
}

/// Joint-space inertia diagonal (with armature) at the current configuration.
JointVec inertia_diagonal(const mjModel* m, mjData* d, const std::vector<int>& dof_adr) {
  mj_forward(m, d);
  std::vector<mjtNum> M(static_cast<std::size_t>(m->nv) * static_cast<std::size_t>(m->nv));
  mj_fullM(m, M.data(), d->qM);
  JointVec out(static_cast<int>(dof_adr.size()));
  for (std::size_t i = 0; i < dof_adr.size(); ++i) {
    const auto k = static_cast<std::size_t>(dof_adr[i]);
    out[static_cast<int>(i)] = M[k * static_cast<std::size_t>(m->nv) + k];
  }
  return out;
}

}  // namespace

Cell::Cell(const model::RobotDescription& robot, const std::optional<model::ToolDescription>& tool,
           const CellParams& params, bool with_hand, HandBehaviour hand)
    : robot_(robot),
      params_(params),
      ft_(params.ft, static_cast<std::uint64_t>(params.seed) * 7919u + 1u) {
  validate_params(params_, "CellParams");
  const double ratio = params_.servo.command_period / params_.physics_dt;
  if (std::round(ratio) < 1.0 || std::abs(ratio - std::round(ratio)) > 1e-9)
    throw ConfigError("CellParams", "servo.command_period",
                      fmt::format("{:g}", params_.servo.command_period),
                      fmt::format("a whole multiple of physics_dt ({:g} s)", params_.physics_dt));
  n_ = robot_.dof();
  model::MjcfOptions o;
  o.timestep = params_.physics_dt;
  o.add_hand = with_hand;
  o.hand_mass = params_.hand.mass;
  mjcf_ = model::make_mjcf(robot_, tool, o);
  m_ = load_mjcf_string(mjcf_, "generated model");
  d_ = mj_makeData(m_);
  for (const auto& j : robot_.joints) {
    const int id = require_id(m_, mjOBJ_JOINT, j.name);
    qpos_adr_.push_back(m_->jnt_qposadr[id]);
    dof_adr_.push_back(m_->jnt_dofadr[id]);
  }
  const int fid = require_id(m_, mjOBJ_SENSOR, "ft_force");
  const int tid = require_id(m_, mjOBJ_SENSOR, "ft_torque");
  ft_force_adr_ = m_->sensor_adr[fid];
  ft_torque_adr_ = m_->sensor_adr[tid];
  tool_body_ = require_id(m_, mjOBJ_BODY, "tool");
  flange_body_ = require_id(m_, mjOBJ_BODY, "ft_sensor_body");
  sensor_site_ = require_id(m_, mjOBJ_SITE, "ft_site");
  tcp_site_ = require_id(m_, mjOBJ_SITE, "tcp_site");
  handle_site_ = require_id(m_, mjOBJ_SITE, "handle_site");
  if (with_hand) {
    hand_body_ = require_id(m_, mjOBJ_BODY, "hand");
    const int hx = require_id(m_, mjOBJ_JOINT, "hand_x");
    hand_qpos_ = m_->jnt_qposadr[hx];
    hand_dof_ = m_->jnt_dofadr[hx];
    hand_ = std::make_unique<OperatorHand>(params_.hand, std::move(hand));
  }
  // Servo gains from the joint inertia at the home configuration (motor side included).
  for (int i = 0; i < n_; ++i) d_->qpos[qpos_adr_[static_cast<std::size_t>(i)]] = robot_.home[i];
  JointVec effort(n_);
  for (int i = 0; i < n_; ++i) effort[i] = robot_.joints[static_cast<std::size_t>(i)].limits.effort;
  servo_ =
      std::make_unique<PositionServo>(params_.servo, inertia_diagonal(m_, d_, dof_adr_), effort);
  reset(robot_.home);
}

Cell::~Cell() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void Cell::reset(const JointVec& q0) {
  if (q0.size() != n_ || !q0.allFinite())
    throw std::invalid_argument("Cell::reset: bad joint vector");
  mj_resetData(m_, d_);
  for (int i = 0; i < n_; ++i) d_->qpos[qpos_adr_[static_cast<std::size_t>(i)]] = q0[i];
  mj_forward(m_, d_);
  servo_->reset(q0);
  if (hand_) {
    const Vec3 handle = vec3_at(d_->site_xpos + 3 * handle_site_);
    const Vec3 start = vec3_at(m_->body_pos + 3 * hand_body_);
    for (int k = 0; k < 3; ++k) d_->qpos[hand_qpos_ + k] = handle[k] - start[k];
    hand_->set_intent(handle, Vec3::Zero());
    mj_forward(m_, d_);
  }
  step_count_ = 0;
  last_hand_ = {};
  read_true_ft();
  ft_.sample(true_ft_, 0.0);
  torque_buf_.setZero(n_);
  // Let the servo settle under gravity (not counted in time): a real robot starts holding still.
  const JointVec hold = q0;
  for (int k = 0; k < static_cast<int>(2.0 / params_.physics_dt); ++k) {
    servo_->set_command(hold);
    mj_step1(m_, d_);
    servo_->update(true_q(), true_qd(), params_.physics_dt, torque_buf_, saturated_);
    for (int i = 0; i < n_; ++i) d_->ctrl[i] = torque_buf_[i];
    if (hand_) {  // the hand waits at the handle, carrying its own weight
      for (int k2 = 0; k2 < 3; ++k2)
        d_->xfrc_applied[6 * hand_body_ + k2] = -params_.hand.mass * gravity_world()[k2];
      for (int k2 = 0; k2 < 3; ++k2) d_->qvel[hand_dof_ + k2] = 0.0;
    }
    mj_step2(m_, d_);
  }
  d_->time = 0.0;
  read_true_ft();
  ft_.sample(true_ft_, 0.0);
}

void Cell::command_joint_positions(const JointVec& q_set) noexcept { servo_->set_command(q_set); }

RobotState Cell::read_joint_state() const noexcept {
  RobotState s;
  s.time = d_->time;
  s.q.resize(n_);
  const double res = params_.encoder_resolution;
  for (int i = 0; i < n_; ++i) {
    const double q = d_->qpos[qpos_adr_[static_cast<std::size_t>(i)]];
    s.q[i] = res > 0 ? res * std::round(q / res) : q;
  }
  return s;
}

void Cell::set_hand_intent(const Vec3& p, const Vec3& v) noexcept {
  if (hand_) hand_->set_intent(p, v);
}

void Cell::add_controller(CellController& c) {
  const double r = c.period() / params_.physics_dt;
  if (!(r >= 1.0) || std::abs(r - std::round(r)) > 1e-9)
    throw ConfigError(
        "Cell", "controller period", fmt::format("{:g}", c.period()),
        fmt::format("a whole multiple of the physics step {:g} s", params_.physics_dt));
  controllers_.push_back({&c, std::lround(r)});
}

double Cell::time() const noexcept { return d_->time; }

void Cell::read_true_ft() noexcept {
  // MuJoCo's force/torque sensors give the wrench the parent (robot side) exerts on the child
  // (tool side) in the site frame; the load convention is its opposite.
  for (int k = 0; k < 3; ++k) {
    true_ft_.force[k] = -d_->sensordata[ft_force_adr_ + k];
    true_ft_.torque[k] = -d_->sensordata[ft_torque_adr_ + k];
  }
}

void Cell::step() {
  // Position- and velocity-dependent quantities at the current time.
  mj_step1(m_, d_);
  for (const Tick& t : controllers_)
    if (step_count_ % t.every == 0) t.c->tick(*this);

  servo_->update(true_q(), true_qd(), params_.physics_dt, torque_buf_, saturated_);
  for (int i = 0; i < n_; ++i) d_->ctrl[i] = torque_buf_[i];

  if (hand_) {
    mjtNum vel[6];
    mj_objectVelocity(m_, d_, mjOBJ_SITE, handle_site_, vel, 0);  // [rot; lin], world axes
    const Vec3 x_g = vec3_at(d_->site_xpos + 3 * handle_site_);
    const Vec3 v_g(vel[3], vel[4], vel[5]);
    const Vec3 x_h = vec3_at(d_->xpos + 3 * hand_body_);
    const Vec3 v_h(d_->qvel[hand_dof_], d_->qvel[hand_dof_ + 1], d_->qvel[hand_dof_ + 2]);
    last_hand_ = hand_->forces(d_->time, x_h, v_h, x_g, v_g);
    // xfrc_applied acts at the body's centre of mass: move the handle force there.
    const Vec3 com = vec3_at(d_->xipos + 3 * tool_body_);
    const Vec3 tau = (x_g - com).cross(last_hand_.on_handle);
    for (int k = 0; k < 3; ++k) {
      d_->xfrc_applied[6 * tool_body_ + k] = last_hand_.on_handle[k];
      d_->xfrc_applied[6 * tool_body_ + 3 + k] = tau[k];
      d_->xfrc_applied[6 * hand_body_ + k] = last_hand_.on_hand[k];
    }
  }
  mj_step2(m_, d_);
  ++step_count_;
  read_true_ft();
  ft_.sample(true_ft_, d_->time, params_.physics_dt);
}

void Cell::run_for(double seconds) {
  const long n = std::lround(seconds / params_.physics_dt);
  for (long k = 0; k < n; ++k) step();
}

JointVec Cell::true_q() const noexcept {
  JointVec q(n_);
  for (int i = 0; i < n_; ++i) q[i] = d_->qpos[qpos_adr_[static_cast<std::size_t>(i)]];
  return q;
}

JointVec Cell::true_qd() const noexcept {
  JointVec qd(n_);
  for (int i = 0; i < n_; ++i) qd[i] = d_->qvel[dof_adr_[static_cast<std::size_t>(i)]];
  return qd;
}

JointVec Cell::applied_torque() const noexcept { return torque_buf_; }

Pose Cell::tcp_pose() const noexcept {
  return {vec3_at(d_->site_xpos + 3 * tcp_site_), quat_from_mat(d_->site_xmat + 9 * tcp_site_)};
}

Pose Cell::flange_pose() const noexcept {
  return {vec3_at(d_->xpos + 3 * flange_body_), quat_from_mat(d_->xmat + 9 * flange_body_)};
}

Pose Cell::ft_sensor_pose() const noexcept {
  return {vec3_at(d_->site_xpos + 3 * sensor_site_),
          quat_from_mat(d_->site_xmat + 9 * sensor_site_)};
}

void Cell::true_sensor_motion(Vec3& a_S, Vec3& w_S, Vec3& alpha_S, Vec3& g_S) const noexcept {
  mjtNum acc[6], vel[6];
  mj_objectAcceleration(m_, d_, mjOBJ_SITE, sensor_site_, acc, 1);  // [rot; lin], site axes
  mj_objectVelocity(m_, d_, mjOBJ_SITE, sensor_site_, vel, 1);
  const Mat3 R = quat_from_mat(d_->site_xmat + 9 * sensor_site_).toRotationMatrix();
  g_S = R.transpose() * gravity_world();
  // MuJoCo's accelerations carry gravity as an offset (the world body "accelerates" at -g).
  a_S = Vec3(acc[3], acc[4], acc[5]) + g_S;
  alpha_S = Vec3(acc[0], acc[1], acc[2]);
  w_S = Vec3(vel[0], vel[1], vel[2]);
}

Vec3 Cell::handle_position() const noexcept { return vec3_at(d_->site_xpos + 3 * handle_site_); }

Vec3 Cell::hand_position() const noexcept {
  return hand_body_ >= 0 ? vec3_at(d_->xpos + 3 * hand_body_) : Vec3::Zero();
}

}  // namespace tandem::sim
