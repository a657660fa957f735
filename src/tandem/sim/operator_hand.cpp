#include "tandem/sim/operator_hand.hpp"

#include <algorithm>

namespace tandem::sim {

bool HandBehaviour::grasping(double t) const noexcept {
  return std::any_of(grasps.begin(), grasps.end(),
                     [t](const auto& g) { return t >= g.first && t < g.second; });
}

HandBehaviour HandBehaviour::from_config(const ConfigNode& node) {
  HandBehaviour b;
  b.arm_stiffness =
      PiecewiseLinear::from_config(node, "arm_stiffness", 800.0, Range::closed(0.0, 1e5));
  b.arm_damping = PiecewiseLinear::from_config(node, "arm_damping", 40.0, Range::closed(0.0, 1e4));
  if (auto g = node.find("grasps")) {
    const char* shape = "a list of [t_grasp, t_release] (s) with t_grasp < t_release";
    if (!g->is_sequence()) g->fail("", g->value_text(), shape);
    for (std::size_t i = 0; i < g->size(); ++i) {
      const ConfigNode k = (*g)[i];
      if (!k.is_sequence() || k.size() != 2) k.fail("", k.value_text(), shape);
      const double t0 = k[0].as_number(Range::non_negative());
      const double t1 = k[1].as_number(Range::non_negative());
      if (!(t1 > t0)) k.fail("", k.value_text(), shape);
      b.grasps.emplace_back(t0, t1);
    }
  }
  return b;
}

OperatorHand::OperatorHand(const HandParams& p, HandBehaviour behaviour)
    : p_(p), b_(std::move(behaviour)) {
  validate_params(p_, "HandParams");
}

void OperatorHand::set_intent(const Vec3& p, const Vec3& v) noexcept {
  if (p.allFinite() && v.allFinite()) {
    intent_p_ = p;
    intent_v_ = v;
  }
}

HandForces OperatorHand::forces(double t, const Vec3& x_h, const Vec3& v_h, const Vec3& x_g,
                                const Vec3& v_g) noexcept {
  HandForces f;
  f.grasping = b_.grasping(t);
  const double k_arm = b_.arm_stiffness(t), d_arm = b_.arm_damping(t);
  // Co-contraction changes the arm's stiffness, not the force it is applying: the spring force
  // obeys d/dt F = K(t) d/dt e (e = intent - hand), i.e. K(t) e minus the accumulated K' e, so
  // stiffening with the hand off its intent does not kick the handle. Constant K: F = K e.
  const Vec3 e = intent_p_ - x_h;
  if (have_time_ && t > last_t_) stiffening_offset_ += (k_arm - last_k_) * e;
  last_t_ = t;
  last_k_ = k_arm;
  have_time_ = true;
  f.on_hand = k_arm * e - stiffening_offset_ + d_arm * (intent_v_ - v_h) - p_.mass * gravity_world();
  if (f.grasping) {
    if (!was_grasping_) {
      grasp_start_ = t;
      grasp_offset_ = x_h - x_g;
    }
    const double fade = p_.grasp_settle_time > 0
                            ? std::clamp(1.0 - (t - grasp_start_) / p_.grasp_settle_time, 0.0, 1.0)
                            : 0.0;
    const Vec3 stretch = (x_h - x_g) - fade * grasp_offset_;
    const Vec3 grip = p_.grip_stiffness * stretch + p_.grip_damping * (v_h - v_g);
    f.on_handle = grip;
    f.on_hand -= grip;
  }
  was_grasping_ = f.grasping;
  return f;
}

}  // namespace tandem::sim
