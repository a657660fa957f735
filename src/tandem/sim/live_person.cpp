#include "tandem/sim/live_person.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "tandem/core/minimum_jerk_shape.hpp"
#include "tandem/core/numbers.hpp"

namespace tandem::sim {

const char* to_string(LiveTarget t) noexcept {
  switch (t) {
    case LiveTarget::home:
      return "home";
    case LiveTarget::object:
      return "object";
    case LiveTarget::tool:
      return "tool";
  }
  return "?";
}

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

const LivePersonParams& checked(const LivePersonParams& p) {
  validate_params(p, "LivePersonParams");
  auto order = [](const char* key, double lo, double hi, const char* lo_key) {
    if (lo > hi)
      throw ConfigError("LivePersonParams", key, fmt::format("{}", hi),
                        fmt::format("at least {} = {}", lo_key, lo));
  };
  order("rest_max", p.rest_min, p.rest_max, "rest_min");
  order("dwell_max", p.dwell_min, p.dwell_max, "dwell_min");
  for (std::size_t i = 0; i < p.objects.size(); ++i)
    if (!p.objects[i].allFinite())
      throw ConfigError("LivePersonParams", fmt::format("objects[{}]", i), "non-finite",
                        "finite positions, m");
  for (std::size_t i = 0; i < p.script.size(); ++i)
    if (p.script[i] < -1 || p.script[i] >= static_cast<int>(p.objects.size()))
      throw ConfigError("LivePersonParams", fmt::format("script[{}]", i),
                        fmt::format("{}", p.script[i]),
                        fmt::format("-1 (the tool) or an object index 0..{}",
                                    static_cast<int>(p.objects.size()) - 1));
  if (p.script.empty() && !p.on_demand && p.objects.empty() && p.tool_probability < 1.0)
    throw ConfigError("LivePersonParams", "objects", "[]",
                      "at least one object, or tool_probability = 1");
  return p;
}

HumanMotionParams standing_body(const LivePersonParams& p) {
  HumanMotionParams b = p.body;
  b.seed = p.seed;
  // A short step up to the table, then standing for good: the scripted reach is never reached.
  b.start = b.stand + Vec3(0.4, 0.0, 0.0);
  b.t_start = 0.0;
  b.stand_before = 1e6;
  return b;
}

ReachingSceneParams scene_of(const LivePersonParams& p) {
  ReachingSceneParams s;
  s.home = p.home;
  s.objects = p.objects;
  s.object_jitter = p.object_jitter;
  s.tempo = p.tempo;
  return s;
}

std::size_t bone_index(model::SkeletonJoint from, model::SkeletonJoint to) {
  for (std::size_t b = 0; b < model::kBones.size(); ++b)
    if (model::kBones[b].from == from && model::kBones[b].to == to) return b;
  return 0;
}

/// A link frame whose z axis runs along `dir` (unit), x and y fixed by the horizontal `left`.
Quat link_frame(const Vec3& dir, const Vec3& left) {
  Vec3 y = dir.cross(left);
  if (y.norm() < 1e-6) y = dir.unitOrthogonal();
  y.normalize();
  const Vec3 x = y.cross(dir);
  Mat3 R;
  R << x, y, dir;
  return Quat(R).normalized();
}

}  // namespace

LivePerson::LivePerson(const LivePersonParams& p,
                       const std::array<double, model::kBones.size()>& bone_lengths)
    : p_(checked(p)),
      body_(standing_body(p_), bone_lengths),
      person_(sample_person(scene_of(p_), 0, static_cast<std::uint64_t>(p_.seed))),
      rng_(static_cast<std::uint64_t>(p_.seed) * 0x9E3779B97F4A7C15ull + 0x243F6A8885A308D3ull) {
  using J = model::SkeletonJoint;
  const bool right = p_.body.right_hand;
  const auto& b = body_.bone_lengths();
  upper_arm_ = b[bone_index(right ? J::shoulder_right : J::shoulder_left,
                            right ? J::elbow_right : J::elbow_left)];
  forearm_ =
      b[bone_index(right ? J::elbow_right : J::elbow_left, right ? J::wrist_right : J::wrist_left)];
  forearm_hand_ =
      forearm_ +
      b[bone_index(right ? J::wrist_right : J::wrist_left, right ? J::hand_right : J::hand_left)];
  std::uniform_real_distribution<double> u(0.0, 2.0 * kPi);
  for (double& ph : tremor_phase_) ph = u(rng_);
  reaches_.reserve(1024);  // a reach every second or two: hours before step() would grow it
  // At rest at home from the start; the first reach once standing at the table.
  plan_.from = plan_.to = person_.home;
  plan_.t0 = -1.0;
  plan_.T = 0.5;
  phase_ = Phase::resting;
  phase_until_ = std::max(p_.initial_rest, body_.timeline().still_start);
  next_ = LiveTarget::home;
}

model::SkeletonJoint LivePerson::hand_joint() const noexcept {
  return p_.body.right_hand ? model::SkeletonJoint::hand_right : model::SkeletonJoint::hand_left;
}

double LivePerson::phase_of(double t) const noexcept {
  const double tau = std::clamp((t - plan_.t0) / plan_.T, 0.0, 1.0);
  const double bump = tau * (1.0 - tau);
  return minimum_jerk_shape(tau + plan_.asym * bump +
                            plan_.pace * std::sin(2.0 * kPi * tau) * bump);
}

Vec3 LivePerson::planned_hand(double t) const noexcept {
  const double s = phase_of(t);
  return plan_.from + (plan_.to - plan_.from) * s + plan_.arc * (4.0 * s * (1.0 - s));
}

Vec3 LivePerson::hand(double t) const noexcept {
  const double w = 2.0 * kPi * person_.tremor_frequency * t;
  return planned_hand(t) +
         person_.tremor_amplitude * Vec3(std::sin(w + tremor_phase_[0]),
                                         std::sin(1.07 * w + tremor_phase_[1]),
                                         0.7 * std::sin(0.93 * w + tremor_phase_[2]));
}

double LivePerson::lean_at(double t) const noexcept {
  return plan_.lean_from + (plan_.lean_to - plan_.lean_from) * phase_of(t);
}

double LivePerson::lean_for(const Vec3& target) const noexcept {
  using J = model::SkeletonJoint;
  const model::SkeletonFrame f = body_.skeleton(t_);
  const Vec3 pelvis = f.position[model::index(J::pelvis)];
  Vec3 left = f.position[model::index(J::hip_left)] - f.position[model::index(J::hip_right)];
  left.z() = 0.0;
  if (left.norm() < 1e-6) return 0.0;
  left.normalize();
  const Vec3 shoulder =
      f.position[model::index(p_.body.right_hand ? J::shoulder_right : J::shoulder_left)];
  const double want = p_.reach_fraction * (upper_arm_ + forearm_hand_);
  auto distance = [&](double lam) {
    const Eigen::AngleAxisd R(lam, left);
    return (target - (pelvis + R * (shoulder - pelvis))).norm();
  };
  if (distance(0.0) <= want) return 0.0;
  if (distance(p_.max_lean) > want) return p_.max_lean;
  double lo = 0.0, hi = p_.max_lean;
  for (int i = 0; i < 40; ++i) {
    const double m = 0.5 * (lo + hi);
    (distance(m) > want ? lo : hi) = m;
  }
  return hi;
}

bool LivePerson::in_the_way(const Vec3& from, const Vec3& to,
                            const std::vector<Vec3>& robot) const {
  const Vec3 d = to - from;
  const double len2 = d.squaredNorm();
  for (const Vec3& x : robot) {
    if ((x - from).norm() < p_.in_the_way + 0.1) continue;  // what the hand leaves
    const double s = len2 > 1e-12 ? std::clamp((x - from).dot(d) / len2, 0.0, 1.0) : 0.0;
    if ((from + s * d - x).norm() < p_.in_the_way) return true;
  }
  return false;
}

void LivePerson::next_target() {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n_obj = static_cast<int>(person_.objects.size());
  const LiveTarget was = next_;
  const int was_object = next_object_;
  next_object_ = -1;
  if (was == LiveTarget::home) {
    if (!p_.script.empty() || p_.on_demand) {
      if (script_at_ >= p_.script.size()) {
        next_ = LiveTarget::home;  // the script is done: rest for good
        return;
      }
      const int v = p_.script[script_at_++];
      next_ = v < 0 ? LiveTarget::tool : LiveTarget::object;
      next_object_ = v;
    } else if (n_obj == 0 || u(rng_) < p_.tool_probability) {
      next_ = LiveTarget::tool;
    } else {
      next_ = LiveTarget::object;
      next_object_ = std::min(n_obj - 1, static_cast<int>(u(rng_) * n_obj));
    }
    return;
  }
  if (was == LiveTarget::object) {
    const bool chain = u(rng_) < p_.chain_probability;
    if (!p_.script.empty() || p_.on_demand) {
      if (chain && script_at_ < p_.script.size() && p_.script[script_at_] >= 0 &&
          p_.script[script_at_] != was_object) {
        next_ = LiveTarget::object;
        next_object_ = p_.script[script_at_++];
        return;
      }
    } else if (chain && n_obj > 1) {
      int k = std::min(n_obj - 2, static_cast<int>(u(rng_) * (n_obj - 1)));
      if (k >= was_object) ++k;
      next_ = LiveTarget::object;
      next_object_ = k;
      return;
    }
  }
  next_ = LiveTarget::home;
}

void LivePerson::append_script(const std::vector<int>& entries, const std::string& what) {
  for (std::size_t i = 0; i < entries.size(); ++i)
    if (entries[i] < -1 || entries[i] >= static_cast<int>(person_.objects.size()))
      throw ConfigError(what, fmt::format("[{}]", i), fmt::format("{}", entries[i]),
                        fmt::format("-1 (the tool) or an object index 0..{}",
                                    static_cast<int>(person_.objects.size()) - 1));
  if (left_) return;
  p_.script.insert(p_.script.end(), entries.begin(), entries.end());
  if (phase_ == Phase::resting && phase_until_ == kNever) phase_until_ = t_;
}

bool LivePerson::idle() const noexcept {
  return phase_ == Phase::resting && phase_until_ == kNever && script_at_ >= p_.script.size();
}

void LivePerson::leave() noexcept {
  left_ = true;
  p_.script.resize(std::min(script_at_, p_.script.size()));
  p_.on_demand = true;  // nothing drawn either: home, and rest for good
}

void LivePerson::begin_reach(double t, const Vec3& tool, const std::vector<Vec3>& robot) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto in = [&](double a, double b) { return a + (b - a) * u(rng_); };
  const Vec3 from = planned_hand(t);
  auto tool_goal = [&](const Vec3& x) -> Vec3 {
    const Vec3 d = tool - x;
    return d.norm() <= p_.tool_standoff ? x : Vec3(tool - p_.tool_standoff * d.normalized());
  };
  const Vec3 goal = next_ == LiveTarget::tool ? tool_goal(from)
                    : next_ == LiveTarget::object
                        ? person_.objects[static_cast<std::size_t>(next_object_)]
                        : person_.home;
  bool went_round = false;
  const bool blocked = next_ != LiveTarget::tool && in_the_way(from, goal, robot);
  if (phase_ != Phase::waiting) {
    LiveReach r;
    r.index = static_cast<int>(reaches_.size());
    r.target = next_;
    r.object = next_object_;
    r.t_request = t;
    r.from = from;
    reaches_.push_back(r);
    if (blocked && p_.max_wait > 0.0) {
      reaches_.back().waited = true;
      phase_ = Phase::waiting;
      phase_until_ = t + p_.max_wait;
      return;
    }
  }
  went_round = blocked;  // still in the way after the wait (or no waiting at all)
  LiveReach& r = reaches_.back();
  r.went_round = went_round;
  r.t_start = t;
  r.from = from;
  const double d = (goal - from).norm();
  Plan g;
  g.from = from;
  g.to = goal;
  g.t0 = t;
  g.T = std::clamp((person_.duration_offset + person_.duration_per_metre * d) * in(0.9, 1.1),
                   0.5 * p_.tempo, 1.5 * p_.tempo);
  g.asym = std::clamp(person_.asymmetry + in(-0.05, 0.05), -0.3, 0.3);
  g.pace = in(-p_.pace_variation, p_.pace_variation);
  const Vec3 dir = d > 1e-9 ? Vec3((goal - from) / d) : Vec3::UnitX();
  Vec3 side = person_.curvature_direction - person_.curvature_direction.dot(dir) * dir;
  if (side.norm() < 1e-6) side = dir.unitOrthogonal();
  g.arc = side.normalized() * (person_.curvature * in(0.5, 1.5) * d);
  if (went_round) {
    Vec3 up = Vec3::UnitZ() - Vec3::UnitZ().dot(dir) * dir;
    if (up.norm() < 1e-6) up = dir.unitOrthogonal();
    g.arc = up.normalized() * p_.go_round_height;
  }
  g.lean_from = lean_at(t);
  g.lean_to = lean_for(goal);
  plan_ = g;
  phase_ = Phase::reaching;
  r.duration = g.T;
}

void LivePerson::step(double t, const Vec3& tool, const std::vector<Vec3>& robot) {
  const double dt = t - t_;
  t_ = t;
  switch (phase_) {
    case Phase::resting:
      if (t >= phase_until_) {
        next_target();
        if (next_ == LiveTarget::home) {
          phase_until_ = kNever;  // script done
          break;
        }
        begin_reach(t, tool, robot);
      }
      break;
    case Phase::waiting: {
      const Vec3 from = planned_hand(t);
      const Vec3 goal = next_ == LiveTarget::object
                            ? person_.objects[static_cast<std::size_t>(next_object_)]
                            : person_.home;
      if (t >= phase_until_ || !in_the_way(from, goal, robot)) begin_reach(t, tool, robot);
      break;
    }
    case Phase::reaching:
      if (next_ == LiveTarget::tool) {
        // Re-targeted every step at the live tool (approached along the current direction),
        // the aim moving towards it at most retarget_speed.
        const Vec3 d = tool - plan_.from;
        const Vec3 goal = d.norm() <= p_.tool_standoff
                              ? plan_.from
                              : Vec3(tool - p_.tool_standoff * d.normalized());
        const Vec3 move = goal - plan_.to;
        const double max_move = p_.retarget_speed * std::max(dt, 0.0);
        plan_.to += move.norm() > max_move ? Vec3(move.normalized() * max_move) : move;
      }
      if (t >= plan_.t0 + plan_.T) {
        LiveReach& r = reaches_.back();
        r.t_end = plan_.t0 + plan_.T;
        r.to = plan_.to;
        phase_ = Phase::dwelling;
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const double dwell = next_ == LiveTarget::home
                                 ? p_.rest_min + (p_.rest_max - p_.rest_min) * u(rng_)
                                 : p_.dwell_min + (p_.dwell_max - p_.dwell_min) * u(rng_);
        phase_until_ = t + dwell;
      }
      break;
    case Phase::dwelling:
      if (t >= phase_until_) {
        reaches_.back().dwell_end = t;
        next_target();
        if (next_ == LiveTarget::home && reaches_.back().target == LiveTarget::home) {
          phase_ = Phase::resting;  // the rest is over: the next reach is drawn at once
          phase_until_ = t;
          break;
        }
        begin_reach(t, tool, robot);
      }
      break;
  }
  const Vec3 h = hand(t);
  if (have_last_hand_ && dt > 0.0 && !reaches_.empty() && phase_ == Phase::reaching)
    reaches_.back().peak_speed = std::max(reaches_.back().peak_speed, (h - last_hand_).norm() / dt);
  last_hand_ = h;
  have_last_hand_ = true;
}

model::SkeletonFrame LivePerson::skeleton(double t) const noexcept {
  using J = model::SkeletonJoint;
  model::SkeletonFrame f = body_.skeleton(t);
  // The torso leans in about the hips: everything above the pelvis turns about its lateral axis.
  const Vec3 pelvis = f.position[model::index(J::pelvis)];
  Vec3 left = f.position[model::index(J::hip_left)] - f.position[model::index(J::hip_right)];
  left.z() = 0.0;
  left = left.norm() > 1e-6 ? Vec3(left.normalized()) : Vec3::UnitY();
  const Mat3 R = Eigen::AngleAxisd(lean_at(t), left).toRotationMatrix();
  const Quat qR(R);
  for (J j : {J::neck, J::head, J::shoulder_left, J::elbow_left, J::wrist_left, J::hand_left,
              J::shoulder_right, J::elbow_right, J::wrist_right, J::hand_right}) {
    const int i = model::index(j);
    f.position[i] = pelvis + R * (f.position[i] - pelvis);
    f.orientation[i] = (qR * f.orientation[i]).normalized();
  }
  const int ip = model::index(J::pelvis);
  f.orientation[ip] = (qR * f.orientation[ip]).normalized();

  // The reaching arm: shoulder (leaned) to the hand, two links with a straight wrist.
  const bool right = p_.body.right_hand;
  const int is = model::index(right ? J::shoulder_right : J::shoulder_left);
  const int ie = model::index(right ? J::elbow_right : J::elbow_left);
  const int iw = model::index(right ? J::wrist_right : J::wrist_left);
  const int ih = model::index(right ? J::hand_right : J::hand_left);
  const Vec3 S = f.position[is];
  Vec3 H = hand(t);
  const double L1 = upper_arm_, L2 = forearm_hand_;
  Vec3 u = H - S;
  double d = u.norm();
  u = d > 1e-9 ? Vec3(u / d) : Vec3(-Vec3::UnitZ());
  d = std::clamp(d, std::abs(L1 - L2) + 1e-3, 0.999 * (L1 + L2));
  H = S + d * u;  // out of reach: the arm stretched towards it
  const double cb = std::clamp((L1 * L1 + d * d - L2 * L2) / (2.0 * L1 * d), -1.0, 1.0);
  const Vec3 out = right ? Vec3(-left) : left;
  Vec3 pref = -Vec3::UnitZ() + 0.4 * out;
  Vec3 n = pref - pref.dot(u) * u;
  n = n.norm() > 1e-6 ? Vec3(n.normalized()) : u.unitOrthogonal();
  const Vec3 E = S + L1 * (cb * u + std::sqrt(1.0 - cb * cb) * n);
  const Vec3 fore = (H - E).normalized();
  const Vec3 W = E + forearm_ * fore;
  f.position[ie] = E;
  f.position[iw] = W;
  f.position[ih] = H;
  f.orientation[is] = link_frame((E - S).normalized(), left);
  f.orientation[ie] = link_frame(fore, left);
  f.orientation[iw] = link_frame(fore, left);
  f.orientation[ih] = link_frame(fore, left);
  return f;
}

}  // namespace tandem::sim
