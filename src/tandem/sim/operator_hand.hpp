#pragma once
/// The simulated operator's hand at the handle (thesis ch. 2-4; DESIGN.md §8).
///
/// The hand is a point mass m attached to the hand-intent point by the arm's spring-damper
/// K_arm(t), D_arm(t) (relaxed: a few hundred N/m; co-contracted: several thousand N/m;
/// damping tens of N·s/m). A change of K_arm changes the stiffness, not the force: the spring
/// force follows dF/dt = K_arm(t) de/dt (co-contraction is balanced; stiffening does not push). While grasping, the hand is coupled to the handle point by the
/// stiff, damped contact of the grip.
///
/// m is the mass that moves rigidly with the handle: the hand itself, about 0.4-0.6 kg
/// (0.6 % of body mass, Winter, Biomechanics and Motor Control of Human Movement, 2009).
/// The forearm and upper arm (the 1-3 kg "effective arm mass" of the literature) sit behind
/// the wrist and elbow and act here through K_arm and D_arm. Why it matters: a sensed mass
/// rigidly coupled to the handle enters an admittance loop like a negative virtual mass; in
/// this cell (15 Hz servo, 2 ms delay) a coupled mass above ~0.6x the admittance mass
/// destabilises the thesis's M = 1 kg loop whatever the arm stiffness, which real operators
/// do not experience (thesis ch. 3: relaxed users are stable, stiff ones oscillate). The person
/// carries the weight of their own arm (gravity compensated). At grasp the grip starts from zero
/// force: its rest offset is the hand-handle offset at that instant, fading out over
/// `grasp_settle_time`, so grasping never kicks the robot.

#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"
#include "tandem/sim/piecewise_linear.hpp"

namespace tandem::sim {

struct HandParams {
  double mass = 0.5;               ///< kg, mass moving rigidly with the handle (the hand)
  double grip_stiffness = 2.0e4;   ///< N/m, hand-handle contact while grasping
  double grip_damping = 150.0;     ///< N·s/m
  double grasp_settle_time = 0.2;  ///< s

  template <class V>
  void visit(V& v) {
    v("mass", mass, Range::closed(0.2, 10.0), "kg");
    v("grip_stiffness", grip_stiffness, Range::closed(100.0, 1e6), "N/m");
    v("grip_damping", grip_damping, Range::closed(0.0, 1e4), "N·s/m");
    v("grasp_settle_time", grasp_settle_time, Range::closed(0.0, 5.0), "s");
  }
};

/// Time-varying arm impedance and grasp schedule of one simulated operator.
struct HandBehaviour {
  PiecewiseLinear arm_stiffness{800.0};           ///< N/m over time
  PiecewiseLinear arm_damping{40.0};              ///< N·s/m over time
  std::vector<std::pair<double, double>> grasps;  ///< [t_grasp, t_release] intervals, s

  bool grasping(double t) const noexcept;
  /// YAML: {arm_stiffness: n or [[t, K]...], arm_damping: ..., grasps: [[t0, t1], ...]}.
  static HandBehaviour from_config(const ConfigNode& node);
};

/// Forces of the hand model for one physics step (world frame).
struct HandForces {
  Vec3 on_hand{Vec3::Zero()};    ///< N, total external force on the hand mass
  Vec3 on_handle{Vec3::Zero()};  ///< N, force the hand applies to the handle (0 when released)
  bool grasping = false;
};

class OperatorHand {
 public:
  OperatorHand(const HandParams& p, HandBehaviour behaviour);
  /// Where the person wants the hand to be, and how fast it moves (world frame).
  void set_intent(const Vec3& p, const Vec3& v) noexcept;
  /// Forces at time t for the hand state (x_h, v_h) and handle state (x_g, v_g).
  HandForces forces(double t, const Vec3& x_h, const Vec3& v_h, const Vec3& x_g,
                    const Vec3& v_g) noexcept;
  const HandParams& params() const noexcept { return p_; }
  const HandBehaviour& behaviour() const noexcept { return b_; }
  const Vec3& intent() const noexcept { return intent_p_; }

 private:
  HandParams p_;
  HandBehaviour b_;
  Vec3 intent_p_{Vec3::Zero()}, intent_v_{Vec3::Zero()};
  bool was_grasping_ = false;
  double grasp_start_ = 0.0;
  Vec3 grasp_offset_{Vec3::Zero()};
  Vec3 stiffening_offset_{Vec3::Zero()};  // ∫ K'(t) e dt: force not created by co-contraction
  double last_t_ = 0.0, last_k_ = 0.0;
  bool have_time_ = false;
};

}  // namespace tandem::sim
