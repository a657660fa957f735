#include "tandem/sim/human_motion.hpp"
#include "tandem/core/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace tandem::sim {
namespace {

using model::SkeletonJoint;
// Index of each bone in model::kBones (the tree is fixed by model/skeleton.hpp).
constexpr std::size_t kSpine = 0, kNeck = 1, kShoulderL = 2, kUpperArmL = 3, kForearmL = 4,
                      kHandL = 5, kShoulderR = 6, kUpperArmR = 7, kForearmR = 8, kHandR = 9,
                      kHipL = 10, kThighL = 11, kShinL = 12, kHipR = 13, kThighR = 14, kShinR = 15;
// Directions of the bones fixed in the torso / pelvis frame: the shoulders 10° below the neck's
// horizontal, the hip joints 26° below the pelvis's horizontal (joint centres of a Kinect-style
// skeleton; the lengths come from the body description).
constexpr double kShoulderDrop = 10.0 * kPi / 180.0;
constexpr double kHipDrop = 26.0 * kPi / 180.0;
constexpr double kArmAbduction = 6.0 * kPi / 180.0;  // arms hang slightly away from the body
constexpr double kReferenceWalkSpeed = 1.3;          // m/s at which the gait amplitudes hold

double wrap_angle(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

double yaw_of(const Vec3& d) { return std::atan2(d.y(), d.x()); }

Vec3 ground(const Vec3& v) { return {v.x(), v.y(), 0.0}; }

Mat3 rot(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

}  // namespace

std::array<double, model::kBones.size()> default_adult_bone_lengths() noexcept {
  // spine, neck, then left arm (shoulder, upper arm, forearm, hand), right arm, left leg (hip,
  // thigh, shin), right leg: the order of model::kBones.
  return {0.49, 0.17, 0.17, 0.33, 0.26, 0.08, 0.17, 0.33,
          0.26, 0.08, 0.10, 0.43, 0.43, 0.10, 0.43, 0.43};
}

const char* to_string(HumanPhase p) noexcept {
  switch (p) {
    case HumanPhase::waiting:
      return "waiting";
    case HumanPhase::walking_in:
      return "walking_in";
    case HumanPhase::standing:
      return "standing";
    case HumanPhase::reaching:
      return "reaching";
    case HumanPhase::holding:
      return "holding";
    case HumanPhase::returning:
      return "returning";
    case HumanPhase::stepping_back:
      return "stepping_back";
    case HumanPhase::turning:
      return "turning";
    case HumanPhase::walking_out:
      return "walking_out";
    case HumanPhase::gone:
      return "gone";
  }
  return "?";
}

model::SkeletonFrame HumanState::frame() const noexcept {
  model::SkeletonFrame f;
  f.stamp = t;
  f.camera = -1;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    f.position[j] = joints[j].position;
    f.orientation[j] = joints[j].orientation;
    f.valid[j] = true;
  }
  return f;
}

void HumanMotion::Channel::eval(double t, double& q, double& qd, double& qdd) const noexcept {
  q = base;
  qd = 0.0;
  qdd = 0.0;
  for (const Step& s : steps) {
    const double tau = (t - s.t0) / s.T;
    if (tau <= 0.0) continue;
    if (tau >= 1.0) {
      q += s.delta;
      continue;
    }
    const double t2 = tau * tau, t3 = t2 * tau;
    q += s.delta * t3 * (10.0 + tau * (-15.0 + 6.0 * tau));
    qd += s.delta * 30.0 * t2 * (1.0 - tau) * (1.0 - tau) / s.T;
    qdd += s.delta * 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (s.T * s.T);
  }
  for (const Wave& w : waves) {
    const double tau = (t - w.t0) / w.T;
    if (tau <= 0.0 || tau >= 1.0) continue;
    const double u = tau * (1.0 - tau);
    const double win = 64.0 * u * u * u;
    const double win1 = 192.0 * u * u * (1.0 - 2.0 * tau) / w.T;
    const double win2 = 384.0 * u * ((1.0 - 2.0 * tau) * (1.0 - 2.0 * tau) - u) / (w.T * w.T);
    const double om = 2.0 * kPi * w.freq;
    const double sn = std::sin(om * t + w.phase), cs = std::cos(om * t + w.phase);
    const double g = w.offset + sn, g1 = om * cs, g2 = -om * om * sn;
    q += w.amp * win * g;
    qd += w.amp * (win1 * g + win * g1);
    qdd += w.amp * (win2 * g + 2.0 * win1 * g1 + win * g2);
  }
}

int HumanMotion::add_node(const Node& n) {
  nodes_.push_back(n);
  return static_cast<int>(nodes_.size()) - 1;
}

int HumanMotion::add_channel(double base) {
  Channel c;
  c.base = base;
  channels_.push_back(c);
  return static_cast<int>(channels_.size()) - 1;
}

void HumanMotion::forward(double t, NodeStates& s) const noexcept {
  const NodeState world;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    const NodeState& par = n.parent < 0 ? world : s[static_cast<std::size_t>(n.parent)];
    NodeState& c = s[i];
    const Vec3 r = par.R * n.offset;
    c.p = par.p + r;
    c.v = par.v + par.w.cross(r);
    c.a = par.a + par.dw.cross(r) + par.w.cross(par.w.cross(r));
    c.R = par.R * n.fixed_rotation;
    c.w = par.w;
    c.dw = par.dw;
    if (n.type == NodeType::fixed) continue;
    double q = 0.0, qd = 0.0, qdd = 0.0;
    channels_[static_cast<std::size_t>(n.channel)].eval(t, q, qd, qdd);
    const Vec3 ax = c.R * n.axis;  // world axis; turns with the parent
    if (n.type == NodeType::revolute) {
      c.R = c.R * rot(n.axis, q);
      c.w = par.w + ax * qd;
      c.dw = par.dw + ax * qdd + par.w.cross(ax) * qd;
    } else {
      const Vec3 d = ax * q;
      c.p += d;
      c.v += ax * qd + par.w.cross(d);
      c.a += ax * qdd + 2.0 * par.w.cross(ax) * qd + par.dw.cross(d) + par.w.cross(par.w.cross(d));
    }
  }
}

HumanMotion::HumanMotion(const HumanMotionParams& p,
                         const std::array<double, model::kBones.size()>& bone_lengths)
    : p_(p) {
  validate_params(p_, "HumanMotionParams");
  for (std::size_t b = 0; b < bone_lengths.size(); ++b) {
    if (!(bone_lengths[b] > 0.0 && bone_lengths[b] < 1.5)) {
      throw ConfigError("HumanMotion", fmt::format("bone_lengths[{}]", b),
                        fmt::format("{}", bone_lengths[b]), "a length in (0, 1.5) m");
    }
    bones_[b] = bone_lengths[b] * p_.height_scale;
  }
  if (p_.min_lean > p_.max_lean) {
    throw ConfigError("HumanMotionParams", "min_lean", fmt::format("{}", p_.min_lean),
                      fmt::format("at most max_lean = {}", p_.max_lean));
  }
  const double step_back_peak = 1.875 * p_.step_back / p_.step_back_duration;
  if (step_back_peak > 1.6) {
    throw ConfigError("HumanMotionParams", "step_back_duration",
                      fmt::format("{}", p_.step_back_duration),
                      fmt::format("at least {:.3f} s (peak speed 1.875 d / T <= 1.6 m/s)",
                                  1.875 * p_.step_back / 1.6));
  }
  build(p_);
  solve_reach();
}

void HumanMotion::build(const HumanMotionParams& p) {
  // --- The person's variations, drawn in a fixed order from the seed.
  std::mt19937_64 rng(static_cast<std::uint64_t>(p.seed) * 0x9E3779B97F4A7C15ull + 0x51ED27u);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double var = p.variability;
  auto vary = [&](double lo, double hi) { return 1.0 + var * (lo + (hi - lo) * u01(rng)); };
  auto draw = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  const double k_time = vary(-0.1, 0.1);  // this person's tempo
  walk_speed_ = std::min(1.6, p.walk_speed * vary(-0.15, 0.05));
  const double off_r = 0.05 * std::min(var, 1.0) * std::sqrt(u01(rng));
  const double off_a = draw(0.0, 2.0 * kPi);
  const double sway = p.sway_amplitude * vary(-0.5, 0.5);
  const double sway_fx = draw(0.2, 0.4), sway_fy = draw(0.2, 0.4);
  const double sway_px = draw(0.0, 2.0 * kPi), sway_py = draw(0.0, 2.0 * kPi);
  const double stride_f = 0.925 * vary(-0.08, 0.08);
  const double gait_phase = draw(0.0, 2.0 * kPi);
  const double arm_swing = 0.25 * vary(-0.4, 0.4);
  const double hip_amp = 0.35 * vary(-0.1, 0.1);
  const double knee_amp = 0.6 * vary(-0.1, 0.1);
  elbow_rest_ = 0.2 * vary(-0.5, 0.5);

  const double s = p.height_scale;
  const Vec3 start = ground(p.start);
  const Vec3 stand = ground(p.stand) + off_r * Vec3(std::cos(off_a), std::sin(off_a), 0.0);
  const Vec3 exit = ground(p.exit);
  const Vec3 target = p.reach_target;

  // --- Timeline.
  HumanTimeline& tl = timeline_;
  const double D_in = (stand - start).norm();
  const double T_in = std::max(1.0, 1.875 * D_in / walk_speed_);
  const double yaw_in = D_in > 1e-3 ? yaw_of(stand - start) : yaw_of(ground(target) - stand);
  const double yaw_face = yaw_of(ground(target) - stand);
  tl.walk_in_start = p.t_start * k_time;
  tl.arrive = tl.walk_in_start + T_in;
  const double face_turn_start = tl.arrive - 0.3;
  const double face_turn_T = 0.8 * k_time;
  tl.still_start = std::max(tl.arrive, face_turn_start + face_turn_T);
  tl.reach_start = tl.still_start + p.stand_before * k_time;
  tl.reach = tl.reach_start + p.reach_duration * k_time;
  tl.return_start = tl.reach + p.hold_duration * k_time;
  tl.return_end = tl.return_start + p.return_duration * k_time;
  tl.step_back_start = tl.return_end + p.stand_after * k_time;
  const double T_back = p.step_back_duration * k_time;
  tl.step_back_end = tl.step_back_start + T_back;
  const Vec3 back = stand - p.step_back * Vec3(std::cos(yaw_face), std::sin(yaw_face), 0.0);
  const double D_out = (exit - back).norm();
  const double yaw_out = D_out > 1e-3 ? yaw_of(exit - back) : yaw_face;
  tl.turn_start = tl.step_back_end;
  tl.turn_end = tl.turn_start + p.turn_duration * k_time;
  tl.walk_out_start = tl.turn_end;
  const double T_out = std::max(1.0, 1.875 * D_out / walk_speed_);
  tl.walk_out_end = tl.walk_out_start + T_out;
  tl.end = tl.walk_out_end + p.end_rest;

  // --- Channels.
  const int ch_x = add_channel(start.x());
  const int ch_y = add_channel(start.y());
  const int ch_z = add_channel(0.0);  // base set below, once the leg geometry is known
  const int ch_yaw = add_channel(yaw_in);
  ch_lean_ = add_channel(0.0);
  const int ch_roll = add_channel(0.0);
  ch_nod_ = add_channel(0.0);
  const int ch_head_yaw = add_channel(0.0);
  const std::array<int, 2> ch_swing = {add_channel(0.0), add_channel(0.0)};  // left, right
  const int ch_reach = add_channel(0.0);
  const std::array<int, 2> ch_elbow = {add_channel(elbow_rest_), add_channel(elbow_rest_)};
  const std::array<int, 2> ch_hip = {add_channel(0.03), add_channel(0.03)};
  const std::array<int, 2> ch_knee = {add_channel(-0.06), add_channel(-0.06)};
  ch_reach_ = ch_reach;
  ch_elbow_ = ch_elbow[p.right_hand ? 1 : 0];
  auto ch = [&](int i) -> Channel& { return channels_[static_cast<std::size_t>(i)]; };

  // Walks: straight minimum-jerk displacements, with a gait whose amplitude follows the walk's
  // peak speed.
  auto walk = [&](double t0, double T, const Vec3& from, const Vec3& to) {
    ch(ch_x).steps.push_back({t0, T, to.x() - from.x()});
    ch(ch_y).steps.push_back({t0, T, to.y() - from.y()});
    const double D = (to - from).norm();
    if (D < 1e-3) return;
    const double k = std::min(1.2, 1.875 * D / T / kReferenceWalkSpeed);
    for (int side = 0; side < 2; ++side) {  // 0 left, 1 right; the legs in anti-phase
      const double ph = gait_phase + (side == 0 ? kPi : 0.0);
      ch(ch_hip[side]).waves.push_back({t0, T, k * hip_amp, stride_f, ph, 0.0});
      ch(ch_knee[side]).waves.push_back({t0, T, -0.5 * k * knee_amp, stride_f, ph + kPi / 2, 1.0});
      // The arm swings backwards (positive) while the same-side leg swings forwards.
      ch(ch_swing[side]).waves.push_back({t0, T, k * arm_swing, stride_f, ph, 0.0});
    }
    ch(ch_z).waves.push_back({t0, T, 0.012 * k * s, 2.0 * stride_f, 2.0 * gait_phase, 0.0});
    ch(ch_roll).waves.push_back({t0, T, 0.03 * k, stride_f, gait_phase + kPi / 2, 0.0});
  };
  walk(tl.walk_in_start, T_in, start, stand);
  walk(tl.step_back_start, T_back, stand, back);
  walk(tl.walk_out_start, T_out, back, exit);
  ch(ch_yaw).steps.push_back({face_turn_start, face_turn_T, wrap_angle(yaw_face - yaw_in)});
  ch(ch_yaw).steps.push_back(
      {tl.turn_start, tl.turn_end - tl.turn_start, wrap_angle(yaw_out - yaw_face)});
  // Postural sway over the whole stay at the table (a C2 window fades it in and out).
  if (sway > 0.0) {
    const double t0 = tl.arrive - 0.5, T = tl.step_back_start + 0.5 - t0;
    ch(ch_x).waves.push_back({t0, T, sway, sway_fx, sway_px, 0.0});
    ch(ch_y).waves.push_back({t0, T, sway, sway_fy, sway_py, 0.0});
    ch(ch_roll).waves.push_back({t0, T, 0.5 * sway, sway_fy, sway_py + 0.5, 0.0});
  }
  // Lean, head and reaching arm: the amplitudes are solved by solve_reach().
  const double T_reach = tl.reach - tl.reach_start, T_ret = tl.return_end - tl.return_start;
  for (int c : {ch_lean_, ch_nod_, ch_reach, ch_elbow_}) {
    ch(c).steps.push_back({tl.reach_start, T_reach, 0.0});
    ch(c).steps.push_back({tl.return_start, T_ret, 0.0});
  }

  // --- The tree.
  auto revolute = [](int parent, const Vec3& offset, const Mat3& R0, const Vec3& axis, int c) {
    Node n;
    n.parent = parent;
    n.offset = offset;
    n.fixed_rotation = R0;
    n.type = NodeType::revolute;
    n.axis = axis;
    n.channel = c;
    return n;
  };
  auto fixed = [](int parent, const Vec3& offset) {
    Node n;
    n.parent = parent;
    n.offset = offset;
    return n;
  };
  Node nx = fixed(-1, Vec3::Zero());
  nx.type = NodeType::prismatic;
  nx.axis = Vec3::UnitX();
  nx.channel = ch_x;
  const int n_x = add_node(nx);
  Node ny = nx;
  ny.parent = n_x;
  ny.axis = Vec3::UnitY();
  ny.channel = ch_y;
  const int n_y = add_node(ny);
  Node nz = nx;
  nz.parent = n_y;
  nz.axis = Vec3::UnitZ();
  nz.channel = ch_z;
  const int n_z = add_node(nz);
  const Mat3 I = Mat3::Identity();
  const int n_pelvis = add_node(revolute(n_z, Vec3::Zero(), I, Vec3::UnitZ(), ch_yaw));
  const int n_lean = add_node(revolute(n_pelvis, Vec3::Zero(), I, Vec3::UnitY(), ch_lean_));
  const int n_torso = add_node(revolute(n_lean, Vec3::Zero(), I, Vec3::UnitX(), ch_roll));
  const Vec3 neck_in_torso(0.0, 0.0, bones_[kSpine]);
  const int n_neck = add_node(revolute(n_torso, neck_in_torso, I, Vec3::UnitY(), ch_nod_));
  const int n_head_yaw = add_node(revolute(n_neck, Vec3::Zero(), I, Vec3::UnitZ(), ch_head_yaw));
  const int n_head = add_node(fixed(n_head_yaw, Vec3(0.0, 0.0, bones_[kNeck])));

  auto set = [&](SkeletonJoint j, int pos_node, int ori_node) {
    position_node_[static_cast<std::size_t>(model::index(j))] = pos_node;
    orientation_node_[static_cast<std::size_t>(model::index(j))] = ori_node;
  };
  set(SkeletonJoint::pelvis, n_pelvis, n_torso);
  set(SkeletonJoint::neck, n_neck, n_head_yaw);
  set(SkeletonJoint::head, n_head, n_head);

  // Arm at rest in the torso frame: upper arm down (z_U = -z_T), elbow flexing forwards (the
  // forearm turns towards -y_U = +x_T), slightly abducted.
  Mat3 R_arm0;
  R_arm0.col(0) = Vec3(0.0, -1.0, 0.0);
  R_arm0.col(1) = Vec3(-1.0, 0.0, 0.0);
  R_arm0.col(2) = Vec3(0.0, 0.0, -1.0);
  for (int side = 0; side < 2; ++side) {  // 0 left (+y), 1 right (-y)
    const double sy = side == 0 ? 1.0 : -1.0;
    const std::size_t b_sh = side == 0 ? kShoulderL : kShoulderR;
    const std::size_t b_ua = side == 0 ? kUpperArmL : kUpperArmR;
    const std::size_t b_fa = side == 0 ? kForearmL : kForearmR;
    const std::size_t b_hd = side == 0 ? kHandL : kHandR;
    const Vec3 sh_off = neck_in_torso + bones_[b_sh] * Vec3(0.0, sy * std::cos(kShoulderDrop),
                                                            -std::sin(kShoulderDrop));
    const int n_swing = add_node(revolute(n_torso, sh_off, I, Vec3::UnitY(), ch_swing[side]));
    const Mat3 R_rest = rot(Vec3::UnitX(), sy * kArmAbduction) * R_arm0;
    const bool reaching = (side == 1) == p.right_hand;
    Node nu = fixed(n_swing, Vec3::Zero());
    nu.fixed_rotation = R_rest;
    if (reaching) nu = revolute(n_swing, Vec3::Zero(), R_rest, Vec3::UnitX(), ch_reach);
    const int n_upper = add_node(nu);
    const int n_elbow =
        add_node(revolute(n_upper, Vec3(0.0, 0.0, bones_[b_ua]), I, Vec3::UnitX(), ch_elbow[side]));
    const int n_wrist = add_node(fixed(n_elbow, Vec3(0.0, 0.0, bones_[b_fa])));
    const int n_hand = add_node(fixed(n_wrist, Vec3(0.0, 0.0, bones_[b_hd])));
    using J = SkeletonJoint;
    set(side == 0 ? J::shoulder_left : J::shoulder_right, n_swing, n_upper);
    set(side == 0 ? J::elbow_left : J::elbow_right, n_elbow, n_elbow);
    set(side == 0 ? J::wrist_left : J::wrist_right, n_wrist, n_wrist);
    set(side == 0 ? J::hand_left : J::hand_right, n_hand, n_hand);
    if (reaching) {
      node_swing_ = n_swing;
      node_reach_ = n_upper;
      upper_arm_ = bones_[b_ua];
      forearm_hand_ = bones_[b_fa] + bones_[b_hd];
      arm_length_ = upper_arm_ + forearm_hand_;
    }
  }
  // Legs hang from the pelvis frame (not the torso: leaning in is a hip flexion). The flip
  // Rx(pi) points the thigh's z down; a positive hip angle swings the leg forwards.
  const Mat3 R_flip = rot(Vec3::UnitX(), kPi);
  for (int side = 0; side < 2; ++side) {
    const double sy = side == 0 ? 1.0 : -1.0;
    const std::size_t b_hip = side == 0 ? kHipL : kHipR;
    const std::size_t b_th = side == 0 ? kThighL : kThighR;
    const std::size_t b_sn = side == 0 ? kShinL : kShinR;
    const Vec3 hip_off = bones_[b_hip] * Vec3(0.0, sy * std::cos(kHipDrop), -std::sin(kHipDrop));
    const int n_hip = add_node(revolute(n_pelvis, hip_off, R_flip, Vec3::UnitY(), ch_hip[side]));
    const int n_knee =
        add_node(revolute(n_hip, Vec3(0.0, 0.0, bones_[b_th]), I, Vec3::UnitY(), ch_knee[side]));
    const int n_ankle = add_node(fixed(n_knee, Vec3(0.0, 0.0, bones_[b_sn])));
    using J = SkeletonJoint;
    set(side == 0 ? J::hip_left : J::hip_right, n_hip, n_hip);
    set(side == 0 ? J::knee_left : J::knee_right, n_knee, n_knee);
    set(side == 0 ? J::ankle_left : J::ankle_right, n_ankle, n_knee);
  }
  if (static_cast<int>(nodes_.size()) > kMaxNodes) throw std::logic_error("HumanMotion: tree");

  // Pelvis height: the standing ankles at ankle_height above the floor.
  NodeStates st;
  forward(0.0, st);
  const double ankle_z =
      st[static_cast<std::size_t>(position_node_[model::index(SkeletonJoint::ankle_left)])].p.z();
  ch(ch_z).base = p.floor_height + p.ankle_height * s - ankle_z;
}

void HumanMotion::solve_reach() {
  auto ch = [&](int i) -> Channel& { return channels_[static_cast<std::size_t>(i)]; };
  const double t_r = timeline_.reach;
  const Vec3 P = p_.reach_target;
  NodeStates st;
  auto set_lean = [&](double lam) {
    ch(ch_lean_).steps[0].delta = lam;
    ch(ch_lean_).steps[1].delta = -lam;
    ch(ch_nod_).steps[0].delta = 0.3 * lam;  // the head looks down towards the hand
    ch(ch_nod_).steps[1].delta = -0.3 * lam;
  };
  auto distance = [&](double lam) {
    set_lean(lam);
    forward(t_r, st);
    return (P - st[static_cast<std::size_t>(node_swing_)].p).norm();
  };
  const double want = p_.reach_fraction * arm_length_;
  const double lo = p_.min_lean, hi = p_.max_lean;
  double lean = lo;
  if (distance(lo) > want) {
    // First lean on a grid that brings the shoulder close enough, then bisection.
    constexpr int kGrid = 40;
    double prev = lo, best = lo, best_d = distance(lo);
    bool found = false;
    for (int k = 1; k <= kGrid; ++k) {
      const double lam = lo + (hi - lo) * k / kGrid;
      const double d = distance(lam);
      if (d < best_d) {
        best_d = d;
        best = lam;
      }
      if (d <= want) {
        double a = prev, b = lam;
        for (int it = 0; it < 60; ++it) {
          const double m = 0.5 * (a + b);
          (distance(m) > want ? a : b) = m;
        }
        lean = b;
        found = true;
        break;
      }
      prev = lam;
    }
    if (!found) {
      if (best_d > 0.97 * arm_length_) {
        throw ConfigError(
            "HumanMotionParams", "reach_target",
            fmt::format("[{:.3f}, {:.3f}, {:.3f}]", P.x(), P.y(), P.z()),
            fmt::format(
                "a point within reach (0.97 x arm length {:.3f} m) of the shoulder from the "
                "standing point with a lean <= max_lean = {} rad (closest {:.3f} m)",
                arm_length_, p_.max_lean, best_d));
      }
      lean = best;
    }
  }
  set_lean(lean);
  lean_ = lean;
  forward(t_r, st);
  const NodeState& B = st[static_cast<std::size_t>(node_swing_)];  // frame before the shoulder
  const Vec3 S = B.p;
  const double d = (P - S).norm();
  if (d < 0.3 * arm_length_) {
    throw ConfigError("HumanMotionParams", "reach_target",
                      fmt::format("[{:.3f}, {:.3f}, {:.3f}]", P.x(), P.y(), P.z()),
                      fmt::format("a point at least {:.3f} m from the shoulder (is {:.3f} m)",
                                  0.3 * arm_length_, d));
  }
  // Elbow flexion from the shoulder-target distance (law of cosines), then the upper arm turned
  // by gamma off the shoulder-target line, towards an elbow that points down and outwards.
  const double L1 = upper_arm_, L2 = forearm_hand_;
  const double cb = std::clamp((d * d - L1 * L1 - L2 * L2) / (2.0 * L1 * L2), -1.0, 1.0);
  const double beta = std::acos(cb);
  const double gamma = std::atan2(L2 * std::sin(beta), L1 + L2 * std::cos(beta));
  const Vec3 dh = (P - S) / d;
  const Vec3 y_T =
      st[static_cast<std::size_t>(nodes_[static_cast<std::size_t>(node_swing_)].parent)].R.col(1);
  const double side = p_.right_hand ? -1.0 : 1.0;
  Vec3 hint = -Vec3::UnitZ() + 0.6 * side * y_T;
  Vec3 e_perp = hint - hint.dot(dh) * dh;
  if (e_perp.norm() < 1e-3) {  // target straight along the hint: take the torso's backward axis
    const Vec3 back = -st[static_cast<std::size_t>(node_swing_)].R.col(0);
    e_perp = back - back.dot(dh) * dh;
  }
  e_perp.normalize();
  const Vec3 z_U = std::cos(gamma) * dh + std::sin(gamma) * e_perp;
  Vec3 w = dh - dh.dot(z_U) * z_U;
  const Vec3 y_U = w.norm() > 1e-9 ? Vec3(-w.normalized()) : Vec3(-e_perp);
  const Vec3 x_U = y_U.cross(z_U);
  Mat3 R_U;
  R_U << x_U, y_U, z_U;
  const Node& nu = nodes_[static_cast<std::size_t>(node_reach_)];
  const Mat3 R_rel = (B.R * nu.fixed_rotation).transpose() * R_U;
  const Eigen::AngleAxisd aa(R_rel);
  nodes_[static_cast<std::size_t>(node_reach_)].axis = aa.axis();
  ch(ch_reach_).steps[0].delta = aa.angle();
  ch(ch_reach_).steps[1].delta = -aa.angle();
  ch(ch_elbow_).steps[0].delta = beta - elbow_rest_;
  ch(ch_elbow_).steps[1].delta = -(beta - elbow_rest_);
  elbow_ = beta;

  // The hand must now be at the target (a check of the construction above).
  forward(t_r, st);
  const model::SkeletonJoint hand =
      p_.right_hand ? model::SkeletonJoint::hand_right : model::SkeletonJoint::hand_left;
  const Vec3 h = st[static_cast<std::size_t>(position_node_[model::index(hand)])].p;
  if (!((h - P).norm() < 1e-6)) {
    throw std::logic_error(
        fmt::format("HumanMotion: reach solution misses by {} m", (h - P).norm()));
  }
}

void HumanMotion::evaluate(double t, HumanState& out) const noexcept {
  NodeStates st;
  forward(t, st);
  out.t = t;
  out.phase = phase(t);
  for (std::size_t j = 0; j < out.joints.size(); ++j) {
    const NodeState& a = st[static_cast<std::size_t>(position_node_[j])];
    const NodeState& o = st[static_cast<std::size_t>(orientation_node_[j])];
    HumanJointState& js = out.joints[j];
    js.position = a.p;
    js.velocity = a.v;
    js.acceleration = a.a;
    js.orientation = Quat(o.R).normalized();
    js.angular_velocity = o.w;
    js.angular_acceleration = o.dw;
  }
}

HumanState HumanMotion::state(double t) const noexcept {
  HumanState s;
  evaluate(t, s);
  return s;
}

model::SkeletonFrame HumanMotion::skeleton(double t) const noexcept { return state(t).frame(); }

HumanPhase HumanMotion::phase(double t) const noexcept {
  const HumanTimeline& tl = timeline_;
  if (t < tl.walk_in_start) return HumanPhase::waiting;
  if (t < tl.still_start) return HumanPhase::walking_in;
  if (t < tl.reach_start) return HumanPhase::standing;
  if (t < tl.reach) return HumanPhase::reaching;
  if (t < tl.return_start) return HumanPhase::holding;
  if (t < tl.return_end) return HumanPhase::returning;
  if (t < tl.step_back_start) return HumanPhase::standing;
  if (t < tl.step_back_end) return HumanPhase::stepping_back;
  if (t < tl.turn_end) return HumanPhase::turning;
  if (t < tl.walk_out_end) return HumanPhase::walking_out;
  return HumanPhase::gone;
}

}  // namespace tandem::sim
